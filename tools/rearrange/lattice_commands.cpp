// Lattice subcommands: generate, validate, plan, analyze (and, declared elsewhere, simulate,
// rollout, render).
#include <cmath>
#include <iostream>
#include <memory>

#include "cli.h"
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

struct GenerateArgs {
  std::pair<double, double> shape{0, 0};
  lat::GeneratorDef def;  // buffers and costs
  std::uint64_t seed = 1;
  std::string out;
};

// --shape: R and C whole and positive.
CLI::Validator positiveIntegers() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto x = text.find('x');
        for (const std::string& side : {text.substr(0, x), text.substr(x + 1)}) {
          const double v = std::strtod(side.c_str(), nullptr);
          if (!(v >= 1) || v != std::floor(v) || v > 2147483647.0)
            return "must be positive integers, got '" + text + "'";
        }
        return "";
      },
      "");
}

int generate(const GenerateArgs& a) {
  lat::GeneratorDef def = a.def;
  def.rows = static_cast<int>(a.shape.first);
  def.cols = static_cast<int>(a.shape.second);
  Rng rng(a.seed);
  const lat::Instance inst = lat::generateInstance(def, rng);
  emit(lat::toText(lat::instanceToJson(inst)), a.out);
  return 0;
}

int validate(const std::string& instance, const std::string& plan_path) {
  const lat::Instance inst = lat::readInstanceFile(instance);
  const lat::Plan plan = lat::readPlanFile(plan_path);
  const lat::ValidationResult v = lat::validatePlan(inst, plan.operations);
  std::cout << lat::validationToJson(v).dump() << "\n";
  return v.valid ? 0 : 1;
}

int plan(const PlanArgs& a) {
  const auto& registry = lat::latticePlanners();
  if (a.planner == "list") {
    printPlannerList(registry);
    return 0;
  }
  const PlanRequest req = readPlanRequest(a);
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
  auto planner = registry.create(req.planner, a.options);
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

int analyze(const std::string& instance) {
  const lat::Instance inst = lat::readInstanceFile(instance);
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

void declareLatticeCommands(Commands& cli) {
  CLI::App& lattice = cli.add(cli.root(), "lattice", "lattice rearrangement: generate, validate, plan, analyze, simulate, rollout, render",
                              "  Exit codes: 0 success, 1 invalid plan or no plan within the limit, 2 bad input or usage.");
  lattice.group(kLatticeGroup);
  {
    auto a = std::make_shared<GenerateArgs>();
    CLI::App& c = cli.add(lattice, "generate", "a random start permutation of an R x C lattice, goal ordered",
                          "  Object o's goal is cell o.", [a] { return generate(*a); });
    pairOption(c, "--shape", a->shape, 'x', "RxC", "rows x columns, e.g. 1x8 or 4x4")
        ->required()
        ->check(positiveIntegers());
    option(c, "--buffers", a->def.buffers, "K", "the number of buffers")
        ->check(numberCheck("1.." + std::to_string(lat::kMaxBuffers), "in 1.." + std::to_string(lat::kMaxBuffers),
                            [](double k) { return k >= 1 && k <= lat::kMaxBuffers; }));
    option(c, "--pick-swap-cost", a->def.pick_swap_cost, "X", "the cost of one pick-n-swap")->check(nonNegative());
    option(c, "--travel-cost", a->def.travel_cost, "Y", "the cost of a unit of travel")->check(nonNegative());
    option(c, "--seed", a->seed, "S", "the seed of the start permutation");
    option(c, "-o", a->out, "FILE", "write the instance here (default: stdout)");
  }
  {
    auto a = std::make_shared<std::pair<std::string, std::string>>();
    CLI::App& c = cli.add(lattice, "validate", "replay a plan on an instance: {valid, reason, operations, cost}",
                          "  Exit 0 valid, 1 invalid plan, 2 bad input.",
                          [a] { return validate(a->first, a->second); });
    positional(c, "INSTANCE", a->first, "the instance file");
    positional(c, "PLAN", a->second, "the plan file");
  }
  declarePlanCommand(cli, lattice, "lattice", plan);
  {
    auto a = std::make_shared<std::string>();
    CLI::App& c = cli.add(
        lattice, "analyze", "the permutation structure of an instance, as JSON",
        "  Cycles (in cycle order), N*, lower bounds, and for 1 x m or m x 1 lattices the cycle\n"
        "  groups, uncovered length G and D*_1.",
        [a] { return analyze(*a); });
    positional(c, "INSTANCE", *a, "the instance file");
  }
  declareLatticeSimulateCommand(cli, lattice);
  declareLatticeRolloutCommand(cli, lattice);
  declareLatticeRenderCommand(cli, lattice);
}

}  // namespace rearrange::cli
