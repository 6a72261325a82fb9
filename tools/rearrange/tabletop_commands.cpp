// Tabletop subcommands: generate, import-trlb, validate, plan.
#include <algorithm>
#include <iostream>
#include <optional>
#include <sstream>

#include "args.h"
#include "commands.h"
#include "command_plan.h"
#include "plan_request.h"
#include "rearrange/common/input_error.h"
#include "rearrange/common/json_reader.h"
#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/dependency_graph.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/trlb_import.h"
#include "rearrange/tabletop/validator.h"

namespace rearrange::cli {
namespace tt = rearrange::tabletop;

namespace {


Json costJson(const tt::PlanCost& c) {
  return Json{{"travel", c.travel}, {"manipulation", c.manipulation}, {"total", c.total}};
}

}  // namespace

int generateCommand(const ArgList& argv) {
  const char* usage =
      "rearrange generate --objects N --density D [--table W,H] [--robot stationary|mobile]\n"
      "                   [--manipulation-cost MC] [--separation K] [--seed S] [--time-limit SEC]\n"
      "                   [-o FILE]\n"
      "  n equal disks of radius sqrt(D*W*H/(pi*n)); start and goal each a random valid\n"
      "  arrangement. Defaults: --table 1,1 --robot stationary --manipulation-cost 0.001\n"
      "  (the papers' 1 unit on a 1000-unit table) --separation 1.04 --seed 1 --time-limit 60.\n"
      "  Exit 0 written, 1 no instance within --time-limit (nothing written), 2 bad input.";
  Args a(argv, {"--objects", "--density", "--table", "--robot", "--manipulation-cost", "--separation",
                "--seed", "-o", "--name", "--time-limit"});
  if (a.help()) {
    std::cout << usage << "\n";
    return 0;
  }
  a.requirePositional(0, 0, usage);
  if (!a.has("--objects")) throw InputError("--objects: is required");
  if (!a.has("--density")) throw InputError("--density: is required");
  tt::GeneratorDef def;
  def.objects = static_cast<int>(std::clamp<std::int64_t>(a.integer("--objects", 0), -1, 1 << 30));
  def.density = a.number("--density", 0);
  const auto [w, h] = a.pair("--table", {1.0, 1.0}, ',');
  def.table = tt::Table{w, h};
  def.robot = tt::parseRobotType(a.text("--robot", "stationary"), "--robot");
  def.manipulation_cost = a.number("--manipulation-cost", def.manipulation_cost);
  def.separation = a.number("--separation", def.separation);
  const std::uint64_t seed = a.seed("--seed", 1);
  def.name = a.text("--name", "generated n=" + std::to_string(def.objects) + " D=" +
                                  a.text("--density", "") + " seed=" + std::to_string(seed));
  const double limit = a.number("--time-limit", 60.0);
  if (!(limit > 0)) throw InputError("--time-limit: must be positive, got " + a.text("--time-limit", ""));
  def.termination = Termination::timeLimit(limit);
  Rng rng(seed);
  const std::optional<tt::Instance> inst = tt::generateInstanceWithin(def, rng);
  if (!inst) {
    // a runtime outcome, not bad input: the same request may succeed with a longer limit
    std::cerr << "generate: no instance within the time limit of " << limit
              << " s (--time-limit); nothing written\n";
    return 1;
  }
  emit(tt::toText(tt::instanceToJson(*inst)), a.text("-o", ""));
  return 0;
}

int importTrlbCommand(const ArgList& argv) {
  const char* usage =
      "rearrange import-trlb START.json GOAL.json [--scale S] [--robot stationary|mobile] [-o FILE]\n"
      "  Two files of the public TRLB disk suite -> one instance; S units = 1 m (default 1000).";
  Args a(argv, {"--scale", "--robot", "-o"});
  if (a.help()) {
    std::cout << usage << "\n";
    return 0;
  }
  a.requirePositional(2, 2, usage);
  tt::TrlbImportDef def;
  def.units_per_metre = a.number("--scale", def.units_per_metre);
  def.robot = tt::parseRobotType(a.text("--robot", "stationary"), "--robot");
  const tt::Instance inst = tt::importTrlbPair(a.positional()[0], a.positional()[1], def);
  emit(tt::toText(tt::instanceToJson(inst)), a.text("-o", ""));
  return 0;
}

int validateCommand(const ArgList& argv) {
  const char* usage =
      "rearrange validate INSTANCE PLAN\n"
      "  Replays PLAN on INSTANCE; prints {valid, reason, actions, cost}.\n"
      "  Exit 0 valid, 1 invalid plan, 2 bad input.";
  Args a(argv, {});
  if (a.help()) {
    std::cout << usage << "\n";
    return 0;
  }
  a.requirePositional(2, 2, usage);
  const tt::Instance inst = tt::readInstanceFile(a.positional()[0]);
  const tt::Plan plan = tt::readPlanFile(a.positional()[1]);
  const tt::ValidationResult v = tt::validatePlan(inst, plan.actions);
  std::cout << tt::validationToJson(v).dump() << "\n";
  return v.valid ? 0 : 1;
}

int infoCommand(const ArgList& argv) {
  const char* usage =
      "rearrange info INSTANCE [PLAN] [--summary]\n"
      "  One JSON line about an instance (objects, density, robot, lower bound) and, with a plan,\n"
      "  its validity, actions, cost and cost / lower bound; --summary prints one line of text.\n"
      "  Exit 0, or 1 when the plan is invalid.";
  Args a(argv, {}, {"--summary"});
  if (a.help()) {
    std::cout << usage << "\n";
    return 0;
  }
  a.requirePositional(1, 2, usage);
  const tt::Instance inst = tt::readInstanceFile(a.positional()[0]);
  double area = 0;
  std::size_t away = 0;
  for (const tt::Disk& d : inst.disks()) {
    area += 3.14159265358979323846 * d.radius * d.radius;
    if (!tt::samePose(d.start, d.goal)) ++away;
  }
  const double lb = tt::lowerBound(inst);
  const tt::DependencyGraph dg = tt::buildDependencyGraph(inst);
  std::size_t edges = 0, largest_scc = 0;
  for (const auto& succ : dg.successors) edges += succ.size();
  for (const auto& c : tt::stronglyConnectedComponents(dg)) largest_scc = std::max(largest_scc, c.size());
  Json out{{"name", inst.name()},
           {"robot", tt::robotTypeName(inst.robot().type)},
           {"objects", inst.size()},
           {"objects_away_from_goal", away},
           {"density", area / inst.table().area()},
           {"dependency_edges", edges},
           {"largest_strongly_connected_component", largest_scc},
           {"lower_bound", lb}};
  bool valid = true;
  if (a.positional().size() == 2) {
    const tt::Plan plan = tt::readPlanFile(a.positional()[1]);
    const tt::ValidationResult v = tt::validatePlan(inst, plan.actions);
    valid = v.valid;
    out["plan"] = {{"planner", plan.planner}, {"valid", v.valid}, {"reason", v.reason}, {"actions", v.actions}};
    if (v.valid) {
      out["plan"]["cost"] = costJson(v.cost);
      out["plan"]["cost_over_lower_bound"] = lb > 0 ? v.cost.total / lb : 1.0;
    }
  }
  if (a.flag("--summary")) {
    std::ostringstream line;
    line.precision(4);
    line << out["robot"].get<std::string>() << ", " << inst.size() << " objects (" << away
         << " away from goal), density " << out["density"].get<double>() << ", " << edges
         << " dependencies, lower bound " << lb;
    if (out.contains("plan")) {
      const Json& p = out["plan"];
      if (p["valid"].get<bool>())
        line << "; plan: valid, " << p["actions"].get<std::size_t>() << " actions, cost "
             << p["cost"]["total"].get<double>() << " (travel " << p["cost"]["travel"].get<double>()
             << " + manipulation " << p["cost"]["manipulation"].get<double>() << "), "
             << p["cost_over_lower_bound"].get<double>() << " x lower bound";
      else
        line << "; plan: INVALID, " << p["reason"].get<std::string>();
    }
    std::cout << line.str() << "\n";
  } else {
    std::cout << out.dump() << "\n";
  }
  return valid ? 0 : 1;
}

int planCommand(const ArgList& argv) {
  const char* usage =
      "rearrange plan INSTANCE --planner NAME [--time-limit SEC] [--iterations N] [--seed S]\n"
      "               [--option NAME=VALUE]... [-o PLAN]\n"
      "rearrange plan --planner list\n"
      "rearrange plan INSTANCE --command \"PROGRAM ARGS...\" [--time-limit SEC] [--iterations N] [--seed S] [-o PLAN]\n"
      "  Exit 0 solved, 1 no plan within the limit, 2 bad input. Ctrl-C stops the planner and\n"
      "  keeps the best plan so far (exit 0), or exits 130 when it had none. --command runs an\n"
      "  external planner in any language through /bin/sh: the instance on its stdin,\n"
      "  REARRANGE_TIME_LIMIT, REARRANGE_SEED, REARRANGE_FAMILY (REARRANGE_ITERATIONS) in its\n"
      "  environment, one plan on its stdout, re-checked by the validator (exit 1 when invalid).";
  const Args a = parsePlanArgs(argv);
  if (a.help()) {
    std::cout << usage << "\n";
    return 0;
  }
  const auto& registry = tt::tabletopPlanners();
  if (a.text("--planner", "") == "list") {
    printPlannerList(registry);
    return 0;
  }
  const PlanRequest req = readPlanRequest(a, usage);
  const tt::Instance inst = tt::readInstanceFile(req.instance_path);
  if (!req.command.empty()) {
    struct Io {
      std::string instance_text(const tt::Instance& i) const { return tt::toText(tt::instanceToJson(i)); }
      tt::Plan plan_from_json(const Json& j) const { return tt::planFromJson(j); }
      std::string plan_text(const tt::Plan& p) const { return tt::toText(tt::planToJson(p)); }
      tt::ValidationResult validate(const tt::Instance& i, const tt::Plan& p) const {
        return tt::validatePlan(i, p.actions);
      }
    };
    return planWithCommand<tt::Instance, tt::Plan>(req, "tabletop", inst, Io{});
  }
  auto planner = registry.create(req.planner, a.all("--option"));
  Rng rng(req.seed);
  tt::Plan plan;
  {
    const InterruptGuard ctrl_c;
    plan = planner->solve(inst, req.termination, rng);
  }
  plan.stats.seed = req.seed;
  const std::string& name = req.planner;
  const std::string& out_path = req.out_path;
  emit(tt::toText(tt::planToJson(plan)), out_path);
  std::cerr << name << ": " << tt::solveStatusName(plan.status) << ", " << plan.actions.size()
            << " actions, cost " << plan.cost.total << " (lower bound " << plan.stats.lower_bound << ") in "
            << plan.stats.planning_time_s << " s\n";
  return planExitCode(name, plan.status == tt::SolveStatus::kSolved);
}

}  // namespace rearrange::cli
