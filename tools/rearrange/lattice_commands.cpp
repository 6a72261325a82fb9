// Lattice subcommands: generate, validate, plan, analyze.
#include <cmath>
#include <iostream>

#include "args.h"
#include "commands.h"
#include "command_plan.h"
#include "plan_request.h"
#include "rearrange/common/input_error.h"
#include "rearrange/common/json_reader.h"
#include "rearrange/lattice/cost.h"
#include "rearrange/lattice/generator.h"
#include "rearrange/lattice/io.h"
#include "rearrange/lattice/planner.h"
#include "rearrange/lattice/structure.h"
#include "rearrange/lattice/validator.h"

namespace rearrange::cli {
namespace lat = rearrange::lattice;

namespace {

constexpr const char* kLatticeUsage = R"(usage: rearrange lattice SUBCOMMAND [ARGS] [--help]

  generate  --shape RxC [--buffers K] [--pick-swap-cost X] [--travel-cost Y] [--seed S] [-o FILE]
  validate  INSTANCE PLAN
  plan      INSTANCE --planner NAME|list [--time-limit SEC] [--iterations N] [--seed S] [-o PLAN]
  analyze   INSTANCE
  simulate  INSTANCE PLAN [-o REPORT] [--tolerance MM] [--render DIR ...]

Exit codes: 0 success, 1 invalid plan or no plan within the limit, 2 bad input or usage.
)";


int positiveInt(double x, const std::string& flag, const std::string& text) {
  if (!(x >= 1) || x != std::floor(x) || x > 2147483647.0)
    throw InputError(flag + ": must be positive integers, got '" + text + "'");
  return static_cast<int>(x);
}

int generate(const ArgList& argv) {
  const char* usage =
      "rearrange lattice generate --shape RxC [--buffers K] [--pick-swap-cost X] [--travel-cost Y]\n"
      "                           [--seed S] [-o FILE]\n"
      "  A random start permutation of the R x C lattice, goal ordered (object o in cell o).\n"
      "  Defaults: --buffers 1 --pick-swap-cost 1 --travel-cost 1 --seed 1.";
  Args a(argv, {"--shape", "--buffers", "--pick-swap-cost", "--travel-cost", "--seed", "-o"});
  if (a.help()) {
    std::cout << usage << "\n";
    return 0;
  }
  a.requirePositional(0, 0, usage);
  if (!a.has("--shape")) throw InputError("--shape: is required (RxC, e.g. 1x8 or 4x4)");
  const auto [r, c] = a.pair("--shape", {0, 0}, 'x');
  lat::GeneratorDef def;
  def.rows = positiveInt(r, "--shape", a.text("--shape", ""));
  def.cols = positiveInt(c, "--shape", a.text("--shape", ""));
  const std::int64_t k = a.integer("--buffers", 1);
  if (k < 1 || k > lat::kMaxBuffers)
    throw InputError("--buffers: must be in 1.." + std::to_string(lat::kMaxBuffers) + ", got " +
                     a.text("--buffers", ""));
  def.buffers = static_cast<int>(k);
  def.pick_swap_cost = a.number("--pick-swap-cost", 1.0);
  def.travel_cost = a.number("--travel-cost", 1.0);
  if (def.pick_swap_cost < 0) throw InputError("--pick-swap-cost: must be non-negative");
  if (def.travel_cost < 0) throw InputError("--travel-cost: must be non-negative");
  Rng rng(a.seed("--seed", 1));
  const lat::Instance inst = lat::generateInstance(def, rng);
  emit(lat::toText(lat::instanceToJson(inst)), a.text("-o", ""));
  return 0;
}

int validate(const ArgList& argv) {
  const char* usage =
      "rearrange lattice validate INSTANCE PLAN\n"
      "  Replays PLAN on INSTANCE; prints {valid, reason, operations, cost}.\n"
      "  Exit 0 valid, 1 invalid plan, 2 bad input.";
  Args a(argv, {});
  if (a.help()) {
    std::cout << usage << "\n";
    return 0;
  }
  a.requirePositional(2, 2, usage);
  const lat::Instance inst = lat::readInstanceFile(a.positional()[0]);
  const lat::Plan plan = lat::readPlanFile(a.positional()[1]);
  const lat::ValidationResult v = lat::validatePlan(inst, plan.operations);
  std::cout << lat::validationToJson(v).dump() << "\n";
  return v.valid ? 0 : 1;
}

int plan(const ArgList& argv) {
  const char* usage =
      "rearrange lattice plan INSTANCE --planner NAME [--time-limit SEC] [--iterations N] [--seed S]\n"
      "                       [--option NAME=VALUE]... [-o PLAN]\n"
      "rearrange lattice plan --planner list\n"
      "rearrange lattice plan INSTANCE --command \"PROGRAM ARGS...\" [--time-limit SEC] [--iterations N] [--seed S] [-o PLAN]\n"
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
  const auto& registry = lat::latticePlanners();
  if (a.text("--planner", "") == "list") {
    printPlannerList(registry);
    return 0;
  }
  const PlanRequest req = readPlanRequest(a, usage);
  const lat::Instance inst = lat::readInstanceFile(req.instance_path);
  if (!req.command.empty()) {
    struct Io {
      std::string instance_text(const lat::Instance& i) const { return lat::toText(lat::instanceToJson(i)); }
      lat::Plan plan_from_json(const Json& j) const { return lat::planFromJson(j); }
      std::string plan_text(const lat::Plan& p) const { return lat::toText(lat::planToJson(p)); }
      lat::ValidationResult validate(const lat::Instance& i, const lat::Plan& p) const {
        return lat::validatePlan(i, p.operations);
      }
    };
    return planWithCommand<lat::Instance, lat::Plan>(req, "lattice", inst, Io{});
  }
  auto planner = registry.create(req.planner, a.all("--option"));
  Rng rng(req.seed);
  lat::Plan result;
  {
    const InterruptGuard ctrl_c;
    result = planner->solve(inst, req.termination, rng);
  }
  result.stats.seed = req.seed;
  const std::string& name = req.planner;
  const std::string& out_path = req.out_path;
  emit(lat::toText(lat::planToJson(result)), out_path);
  std::cerr << name << ": " << lat::solveStatusName(result.status) << ", " << result.operations.size()
            << " operations, distance " << result.cost.distance << ", cost " << result.cost.total
            << " (lower bound " << result.stats.lower_bound << ") in " << result.stats.planning_time_s << " s\n";
  return planExitCode(name, result.status == lat::SolveStatus::kSolved);
}

int analyze(const ArgList& argv) {
  const char* usage =
      "rearrange lattice analyze INSTANCE\n"
      "  Prints the permutation structure as JSON: cycles (in cycle order), N*, lower bounds, and\n"
      "  for 1 x m or m x 1 lattices the cycle groups, uncovered length G and D*_1.";
  Args a(argv, {});
  if (a.help()) {
    std::cout << usage << "\n";
    return 0;
  }
  a.requirePositional(1, 1, usage);
  const lat::Instance inst = lat::readInstanceFile(a.positional()[0]);
  const std::vector<lat::Cycle> cycles = lat::nonTrivialCycles(inst);
  const lat::LowerBounds lb = lat::lowerBounds(inst);
  Json cyc = Json::array();
  int largest = 0;
  for (const auto& c : cycles) {
    cyc.push_back(c.cells);
    largest = std::max(largest, c.size());
  }
  Json out{{"shape", Json::array({inst.rows(), inst.cols()})},
           {"cells", inst.cells()},
           {"buffers", inst.buffers()},
           {"fixed_points", lat::fixedPoints(inst)},
           {"non_trivial_cycles", cycles.size()},
           {"largest_cycle", largest},
           {"cycles", std::move(cyc)},
           {"n_star", lb.operations},
           {"displacement", lat::displacement(inst)},
           {"lower_bounds",
            {{"operations", lb.operations},
             {"distance", lb.distance},
             {"distance_at_n_star", lb.distance_at_min_operations},
             {"cost", lb.cost}}}};
  if (inst.isOneDimensional()) {
    const auto groups = lat::cycleGroups1D(inst, cycles);
    Json g = Json::array();
    for (const auto& grp : groups)
      g.push_back({{"min", grp.min_cell}, {"max", grp.max_cell}, {"cycles", grp.cycles}});
    out["groups"] = std::move(g);
    out["uncovered_length"] = lat::uncoveredLength1D(groups);
    out["d_star_1"] = lat::optimalSingleBufferDistance1D(inst);
    out["sweep_distance"] = lat::sweepDistance1D(inst);
  } else {
    out["groups"] = nullptr;
    out["uncovered_length"] = nullptr;
    out["d_star_1"] = nullptr;
    out["sweep_distance"] = nullptr;
  }
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace

int latticeCommand(const ArgList& args) {
  if (args.empty()) {
    std::cerr << kLatticeUsage;
    return 2;
  }
  const std::string sub = args[0];
  const ArgList rest(args.begin() + 1, args.end());
  if (sub == "--help" || sub == "-h" || sub == "help") {
    std::cout << kLatticeUsage;
    return 0;
  }
  if (sub == "generate") return generate(rest);
  if (sub == "validate") return validate(rest);
  if (sub == "plan") return plan(rest);
  if (sub == "analyze") return analyze(rest);
  if (sub == "simulate") return latticeSimulateCommand(rest);
  throw InputError("unknown subcommand '" + sub + "' (generate, validate, plan, analyze, simulate)");
}

}  // namespace rearrange::cli
