// mobile-reach against STRAP (issue 16): seeded mobile instances on a 2 x 1 table with robot.reach
// R (default 0.6: every location within reach of its closest boundary point, so every point of
// the table is reachable from some stand), the base starting at the middle of the side y = 0.
// For each (n, D, instance): STRAP under the closest-point model (the instance without reach:
// today's cost), the same STRAP plan with optimal stands (optimizeStands), ORLA* planned without
// the reach and given optimal stands the same way, and mobile-reach on the instance with reach,
// each with the same time limit. Every plan is re-checked by the validator on the instance it
// was planned for (mobile-reach's and the fitted ones on the instance with reach). Prints one row
// per instance and a summary per (n, D): mean costs and the ratio mobile-reach / STRAP (issue
// 16's target: at most 0.7).
// --simulate 1 also executes every plan in the simulator (STRAP's from the closest points, the
// others from their stands; headless, at world_scale = stand_reach / reach, sim/executor.h) and
// prints per plan: success,
// max goal error, executed base path, planned travel (model_travel) and their ratio (issue 16's
// target: within 10%), the corners the plan's way passes and the base passed, and the planned
// path with their quarter circles (model_base_path) and its ratio; a summary line per (n, D)
// counts the successes and the worst ratios.
//
//   mobile_reach_bench [--time-limit S] [--instances K] [--n 9,11,13] [--density 0.2,0.3]
//                      [--reach R] [--seed S] [--simulate 0|1]
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "rearrange/common/rng.h"
#include "rearrange/sim/executor.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/stands.h"
#include "rearrange/tabletop/validator.h"

using namespace rearrange;
using namespace rearrange::tabletop;

namespace {

[[noreturn]] void usage(const std::string& flag, const std::string& why) {
  std::fprintf(stderr, "mobile_reach_bench: %s: %s\n", flag.c_str(), why.c_str());
  std::exit(2);
}

double number(const std::string& flag, const std::string& text, double lo, double hi) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !(v >= lo && v <= hi))
    usage(flag, "must be a number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                    "], got '" + text + "'");
  return v;
}

std::vector<double> numbers(const std::string& flag, const std::string& text, double lo,
                            double hi) {
  std::vector<double> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(number(flag, item, lo, hi));
  if (out.empty()) usage(flag, "needs at least one value");
  return out;
}

struct Run {
  bool valid = false;
  double cost = 0;
  std::size_t actions = 0;
  std::vector<Action> plan;
};

// An executed plan's figures, and the worst of them over a (n, D) group.
struct Executed {
  int runs = 0, successes = 0;
  double worst_ratio = 0, worst_path_ratio = 0, worst_error_mm = 0;

  void add(const char* label, const Instance& inst, const std::vector<Action>& actions) {
    Plan plan;
    plan.actions = actions;
    const sim::SimReport r = sim::simulatePlan(inst, plan);
    const double ratio = r.base_path / r.model_travel;
    const double with_corners = r.base_path / r.model_base_path;
    std::printf("       simulated %-14s %-7s max error %6.3f mm, base path %7.3f, planned travel %7.3f "
                "(ratio %.3f), %d corners planned, %d passed, planned path %7.3f (ratio %.3f), world_scale %.4f%s%s\n",
                label, r.success ? "success" : "FAILED", r.max_goal_error_mm, r.base_path, r.model_travel, ratio,
                r.model_corners, r.base_corners, r.model_base_path, with_corners, r.world_scale,
                r.failures.empty() ? "" : ": ", r.failures.empty() ? "" : r.failures[0].message.c_str());
    std::fflush(stdout);
    ++runs;
    if (r.success) ++successes;
    worst_ratio = std::max(worst_ratio, std::abs(ratio - 1));
    worst_path_ratio = std::max(worst_path_ratio, std::abs(with_corners - 1));
    worst_error_mm = std::max(worst_error_mm, r.max_goal_error_mm);
  }
  void print(const char* label) const {
    if (runs == 0) return;
    std::printf("  executed %s: %d of %d succeeded, worst max goal error %.3f mm, worst |base path / planned "
                "travel - 1| %.3f, worst |base path / planned path - 1| %.3f\n",
                label, successes, runs, worst_error_mm, worst_ratio, worst_path_ratio);
  }
};

Run planOnce(const std::string& planner, const Instance& inst, double limit, std::uint64_t seed) {
  Rng rng(seed);
  const Plan p =
      tabletopPlanners().create(planner, {})->solve(inst, Termination::timeLimit(limit), rng);
  Run r;
  r.valid = p.status == SolveStatus::kSolved && validatePlan(inst, p.actions).valid;
  r.cost = p.cost.total;
  r.actions = p.actions.size();
  r.plan = p.actions;
  return r;
}

// The plan with the stands that minimise the base's travel within reach (optimizeStands), checked
// on the instance with reach; invalid when some location is out of every stand's reach.
Run withStands(const Instance& reachable, const Run& planned) {
  Run fitted;
  if (!planned.valid) return fitted;
  const StandsResult s = optimizeStands(reachable, planned.plan);
  fitted.valid = s.feasible && validatePlan(reachable, s.actions).valid;
  fitted.cost = s.cost.total;
  fitted.actions = s.actions.size();
  fitted.plan = s.actions;
  return fitted;
}

}  // namespace

int main(int argc, char** argv) {
  double limit = 10, reach = 0.6;
  int instances = 3;
  std::uint64_t seed = 1;
  bool simulate = false;
  std::vector<double> sizes = {9, 11, 13}, densities = {0.2, 0.3};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) usage(a, "missing value");
    const std::string v = argv[++i];
    if (a == "--time-limit")
      limit = number(a, v, 0.01, 3600);
    else if (a == "--instances")
      instances = static_cast<int>(number(a, v, 1, 1000));
    else if (a == "--reach")
      reach = number(a, v, 1e-3, 1e6);
    else if (a == "--seed")
      seed = static_cast<std::uint64_t>(number(a, v, 0, 1e15));
    else if (a == "--n")
      sizes = numbers(a, v, 1, 1000);
    else if (a == "--density")
      densities = numbers(a, v, 0.01, 0.6);
    else if (a == "--simulate")
      simulate = number(a, v, 0, 1) > 0;
    else
      usage(a, "unknown flag (--time-limit, --instances, --n, --density, --reach, --seed, --simulate)");
  }
  std::printf(
      "# 2 x 1 table, robot.reach %g, MC 0.001, time limit %g s per planner, base seed %llu\n",
      reach, limit, static_cast<unsigned long long>(seed));
  std::printf("%4s %5s %4s %14s %18s %18s %20s %8s\n", "n", "D", "inst", "strap (closest)",
              "strap + stands", "orla + stands", "mobile-reach", "ratio");
  for (double n : sizes)
    for (double density : densities) {
      double sum_strap = 0, sum_fitted = 0, sum_orla = 0, sum_mine = 0, worst = 0;
      int counted = 0;
      Executed executed_strap, executed_fitted, executed_orla, executed_mine;
      for (int k = 0; k < instances; ++k) {
        const std::uint64_t inst_seed =
            deriveSeed(seed, static_cast<std::uint64_t>(n) * 1000 +
                                 static_cast<std::uint64_t>(density * 100) * 10 + k);
        GeneratorDef def;
        def.objects = static_cast<int>(n);
        def.density = density;
        def.table = {2.0, 1.0};
        def.robot = RobotType::kMobile;
        def.robot_start = Vec2(1.0, 0.0);
        Rng gen(inst_seed);
        const Instance closest = generateInstance(def, gen);  // today's model: no reach
        InstanceDef with = closest.definition();
        with.robot.reach = reach;
        const Instance reachable = Instance::create(with);

        // STRAP and ORLA* under the closest-point model; their plans again with optimal stands
        const Run strap = planOnce("strap", closest, limit, deriveSeed(inst_seed, 1));
        const Run fitted = withStands(reachable, strap);
        const Run orla =
            withStands(reachable, planOnce("orla", closest, limit, deriveSeed(inst_seed, 3)));
        const Run mine = planOnce("mobile-reach", reachable, limit, deriveSeed(inst_seed, 2));
        const bool ok = strap.valid && fitted.valid && orla.valid && mine.valid;
        const double ratio = ok ? mine.cost / strap.cost : 0;
        std::printf(
            "%4g %5.2f %4d %9.3f (%2zu) %13.3f (%2zu) %13.3f (%2zu) %15.3f (%2zu) %8.3f%s\n", n,
            density, k, strap.cost, strap.actions, fitted.cost, fitted.actions, orla.cost,
            orla.actions, mine.cost, mine.actions, ratio,
            ok ? "" : "  (a plan missing or invalid)");
        std::fflush(stdout);
        if (simulate) {
          // STRAP's plan from the closest points: within reach (reach >= 0.5 on a 2 x 1 table)
          if (strap.valid && validatePlan(reachable, strap.plan).valid)
            executed_strap.add("strap", reachable, strap.plan);
          if (fitted.valid) executed_fitted.add("strap + stands", reachable, fitted.plan);
          if (orla.valid) executed_orla.add("orla + stands", reachable, orla.plan);
          if (mine.valid) executed_mine.add("mobile-reach", reachable, mine.plan);
        }
        if (!ok) continue;
        ++counted;
        sum_strap += strap.cost;
        sum_fitted += fitted.cost;
        sum_orla += orla.cost;
        sum_mine += mine.cost;
        worst = std::max(worst, ratio);
      }
      if (counted > 0)
        std::printf(
            "mean n=%g D=%.2f (%d instances): strap %.3f, strap + stands %.3f, orla + stands %.3f, "
            "mobile-reach %.3f, ratio of means %.3f, worst ratio %.3f\n",
            n, density, counted, sum_strap / counted, sum_fitted / counted, sum_orla / counted,
            sum_mine / counted, sum_mine / sum_strap, worst);
      executed_strap.print("strap");
      executed_fitted.print("strap + stands");
      executed_orla.print("orla + stands");
      executed_mine.print("mobile-reach");
    }
  return 0;
}
