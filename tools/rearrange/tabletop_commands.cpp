// Tabletop subcommands: generate, import-trlb, validate, info, plan (and stands, stands_command.cpp).
#include <algorithm>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "cli.h"
#include "command_plan.h"
#include "commands.h"
#include "plan_request.h"
#include "rearrange/common/input_error.h"
#include "rearrange/common/json_reader.h"
#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/dependency_graph.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/stands.h"
#include "rearrange/tabletop/trlb_import.h"
#include "rearrange/tabletop/validator.h"
#include "stands_command.h"

namespace rearrange::cli {
namespace tt = rearrange::tabletop;

namespace {

Json costJson(const tt::PlanCost& c) {
  return Json{{"travel", c.travel}, {"manipulation", c.manipulation}, {"total", c.total}};
}

struct GenerateArgs {
  std::int64_t objects = 0;
  double density = 0;
  std::string density_text;  // as written, for the default name
  std::pair<double, double> table{1.0, 1.0};
  std::string robot = "stationary";
  tt::GeneratorDef def;  // manipulation cost and separation
  std::uint64_t seed = 1;
  std::optional<std::string> name;
  double time_limit = 60;
  std::string out;
};

int generate(const GenerateArgs& a) {
  tt::GeneratorDef def = a.def;
  def.objects = static_cast<int>(std::clamp<std::int64_t>(a.objects, -1, 1 << 30));
  def.density = a.density;
  def.table = tt::Table{a.table.first, a.table.second};
  def.robot = tt::parseRobotType(a.robot, "--robot");
  if (def.reach && def.robot != tt::RobotType::kMobile)
    throw InputError("--reach: only a mobile robot has a reach (--robot mobile)");
  const std::uint64_t seed = a.seed;
  def.name = a.name.value_or("generated n=" + std::to_string(def.objects) + " D=" + a.density_text +
                             " seed=" + std::to_string(seed));
  const double limit = a.time_limit;
  def.termination = Termination::timeLimit(limit);
  Rng rng(seed);
  const std::optional<tt::Instance> inst = tt::generateInstanceWithin(def, rng);
  if (!inst) {
    // a runtime outcome, not bad input: the same request may succeed with a longer limit
    std::cerr << "generate: no instance within the time limit of " << limit
              << " s (--time-limit); nothing written\n";
    return 1;
  }
  emit(tt::toText(tt::instanceToJson(*inst)), a.out);
  return 0;
}

struct ImportTrlbArgs {
  std::string start, goal;
  tt::TrlbImportDef def;
  std::string robot = "stationary";
  std::string out;
};

int importTrlb(const ImportTrlbArgs& a) {
  tt::TrlbImportDef def = a.def;
  def.robot = tt::parseRobotType(a.robot, "--robot");
  const tt::Instance inst = tt::importTrlbPair(a.start, a.goal, def);
  emit(tt::toText(tt::instanceToJson(inst)), a.out);
  return 0;
}

int validate(const std::string& instance, const std::string& plan_path) {
  const tt::Instance inst = tt::readInstanceFile(instance);
  const tt::Plan plan = tt::readPlanFile(plan_path);
  const tt::ValidationResult v = tt::validatePlan(inst, plan.actions);
  std::cout << tt::validationToJson(v).dump() << "\n";
  return v.valid ? 0 : 1;
}

struct InfoArgs {
  std::string instance, plan;
  bool summary = false;
};

int info(const InfoArgs& a) {
  const tt::Instance inst = tt::readInstanceFile(a.instance);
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
  if (!a.plan.empty()) {
    const tt::Plan plan = tt::readPlanFile(a.plan);
    const tt::ValidationResult v = tt::validatePlan(inst, plan.actions);
    valid = v.valid;
    out["plan"] = {{"planner", plan.planner}, {"valid", v.valid}, {"reason", v.reason}, {"actions", v.actions}};
    if (v.valid) {
      out["plan"]["cost"] = costJson(v.cost);
      out["plan"]["cost_over_lower_bound"] = lb > 0 ? v.cost.total / lb : 1.0;
    }
  }
  if (a.summary) {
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

int plan(const PlanArgs& a, bool optimize_stands) {
  const auto& registry = tt::tabletopPlanners();
  if (a.planner == "list") {
    printPlannerList(registry);
    return 0;
  }
  const PlanRequest req = readPlanRequest(a);
  const tt::Instance inst = tt::readInstanceFile(req.instance_path);
  if (optimize_stands) requireStands(inst, req.instance_path);
  // --optimize-stands: a solved plan gets its stands (a location out of reach is an error)
  const auto finish = [&](tt::Plan p) {
    return optimize_stands && p.status == tt::SolveStatus::kSolved
               ? fitStandsReportingTravel(inst, std::move(p))
               : p;
  };
  if (!req.command.empty()) {
    struct Io {
      std::function<tt::Plan(tt::Plan)> finish;
      std::string instance_text(const tt::Instance& i) const { return tt::toText(tt::instanceToJson(i)); }
      // the command's plan as read, with its stands when they are asked for
      tt::Plan plan_from_json(const Json& j) const { return finish(tt::planFromJson(j)); }
      std::string plan_text(const tt::Plan& p) const { return tt::toText(tt::planToJson(p)); }
      tt::ValidationResult validate(const tt::Instance& i, const tt::Plan& p) const {
        return tt::validatePlan(i, p.actions);
      }
    };
    return planWithCommand<tt::Instance, tt::Plan>(req, "tabletop", inst, Io{finish});
  }
  auto planner = registry.create(req.planner, a.options);
  Rng rng(req.seed);
  tt::Plan plan;
  {
    const InterruptGuard ctrl_c;
    // the registered planners plan under the closest-point model, whose stands may be out of
    // reach: with --optimize-stands they plan as if the arm reached everything, and the
    // optimiser then fits the stands to the reach
    plan = planner->solve(optimize_stands ? tt::withoutReach(inst) : inst, req.termination, rng);
  }
  plan.stats.seed = req.seed;
  const std::string& name = req.planner;
  const std::string& out_path = req.out_path;
  try {
    plan = finish(std::move(plan));
  } catch (const InputError& e) {
    // a runtime outcome: the planner's plan asks for what the arm cannot reach
    std::cerr << name << ": the plan's stands: " << e.what() << "; nothing written\n";
    return 1;
  }
  emit(tt::toText(tt::planToJson(plan)), out_path);
  std::cerr << name << ": " << tt::solveStatusName(plan.status) << ", " << plan.actions.size()
            << " actions, cost " << plan.cost.total << " (lower bound " << plan.stats.lower_bound << ") in "
            << plan.stats.planning_time_s << " s\n";
  return planExitCode(name, plan.status == tt::SolveStatus::kSolved);
}

}  // namespace

void declareTabletopCommands(Commands& cli) {
  CLI::App& root = cli.root();
  {
    auto a = std::make_shared<GenerateArgs>();
    CLI::App& c = cli.add(
        root, "generate", "a random tabletop instance",
        "  n equal disks of radius sqrt(D*W*H/(pi*n)); start and goal each a random valid\n"
        "  arrangement. Exit 0 written, 1 no instance within --time-limit (nothing written),\n"
        "  2 bad input.",
        [a] { return generate(*a); });
    option(c, "--objects", a->objects, "N", "the number of disks")->required();
    option(c, "--density", a->density, "D", "total disk area / table area, in (0, 0.7]")
        ->required()
        ->each([a](const std::string& text) { a->density_text = text; });
    pairOption(c, "--table", a->table, ',', "W,H", "the table's sides in m");
    option(c, "--robot", a->robot, "TYPE", "the robot")->check(oneOf({"stationary", "mobile"}));
    option(c, "--reach", a->def.reach, "R",
           "mobile robots: robot.reach, how far from its stand on the boundary the arm picks and places")
        ->check(halfOpenRange(0, 1e6, "m"))
        ->default_str("none");
    option(c, "--manipulation-cost", a->def.manipulation_cost, "MC",
           "cost of one pick and place (the papers' 1 unit on a 1000-unit table)");
    option(c, "--separation", a->def.separation, "K",
           "centres at least K (r_i + r_j) apart and K r from the edges; 1 lets disks touch");
    option(c, "--seed", a->seed, "S", "the seed of the arrangements");
    option(c, "--name", a->name, "TEXT", "the instance's name")->default_str("\"generated n=N D=D seed=S\"");
    option(c, "--time-limit", a->time_limit, "SEC", "give up after this many seconds of wall clock")
        ->check(positive());
    option(c, "-o", a->out, "FILE", "write the instance here (default: stdout)");
    c.group(kTabletopGroup);
  }
  {
    auto a = std::make_shared<ImportTrlbArgs>();
    CLI::App& c = cli.add(root, "import-trlb", "an instance from two files of the public TRLB disk suite",
                          "", [a] { return importTrlb(*a); });
    positional(c, "START.json", a->start, "the start arrangement");
    positional(c, "GOAL.json", a->goal, "the goal arrangement");
    option(c, "--scale", a->def.units_per_metre, "S", "S units of the suite = 1 m");
    option(c, "--robot", a->robot, "TYPE", "the robot")->check(oneOf({"stationary", "mobile"}));
    option(c, "-o", a->out, "FILE", "write the instance here (default: stdout)");
    c.group(kTabletopGroup);
  }
  {
    auto a = std::make_shared<std::pair<std::string, std::string>>();
    CLI::App& c = cli.add(root, "validate", "replay a plan on an instance: {valid, reason, actions, cost}",
                          "  Exit 0 valid, 1 invalid plan, 2 bad input.",
                          [a] { return validate(a->first, a->second); });
    positional(c, "INSTANCE", a->first, "the instance file");
    positional(c, "PLAN", a->second, "the plan file");
    c.group(kTabletopGroup);
  }
  {
    auto a = std::make_shared<InfoArgs>();
    CLI::App& c = cli.add(
        root, "info", "facts about an instance, and about a plan of it",
        "  One JSON line about an instance (objects, density, robot, lower bound) and, with a plan,\n"
        "  its validity, actions, cost and cost / lower bound. Exit 0, or 1 when the plan is invalid.",
        [a] { return info(*a); });
    positional(c, "INSTANCE", a->instance, "the instance file");
    positional(c, "PLAN", a->plan, "a plan file", true);
    flag(c, "--summary", a->summary, "one line of text instead of JSON");
    c.group(kTabletopGroup);
  }
  {
    auto optimize_stands = std::make_shared<bool>(false);
    CLI::App& c = declarePlanCommand(cli, root, "tabletop",
                                     [optimize_stands](const PlanArgs& a) { return plan(a, *optimize_stands); });
    flag(c, "--optimize-stands", *optimize_stands,
         "mobile robots: plan as if the arm reached everywhere, then choose where the base stands "
         "for each pick and place within robot.reach (as `rearrange stands`); an external command "
         "gets the instance as it is");
    c.group(kTabletopGroup);
  }
  declareStandsCommand(cli);
}

}  // namespace rearrange::cli
