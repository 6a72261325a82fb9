// ORLA*'s time when it is optimal within its model (#15): the exact allocation
// (allocation=exact) on seeded instances after the STRAP paper's Fig. 5 suite (density D, n
// objects, the 1 m table with MC = 0.001), both robots, each run to optimality or to the time
// limit. Prints one row per instance (time, whether optimality was proved, the certified gap,
// cost, expansions) and per robot the median and the largest time, how many were proved, and
// the sampled ORLA*'s cost on the same instances for comparison. Every plan is re-checked by
// the validator.
//
//   orla_exact_bench [--n 9] [--density 0.2] [--instances 10] [--time-limit 60] [--seed 1]
//                    [--robots stationary,mobile] [--option key=value]...
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/validator.h"

using namespace rearrange;
using namespace rearrange::tabletop;

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

double counter(const Plan& p, const char* key) {
  const auto it = p.stats.counters.find(key);
  return it == p.stats.counters.end() ? -1 : it->second;
}

}  // namespace

int main(int argc, char** argv) {
  int n = 9, instances = 10;
  double density = 0.2, time_limit = 60;
  std::uint64_t seed = 1;
  std::vector<std::string> robot_names = {"stationary", "mobile"};
  std::vector<std::string> options = {"allocation=exact"};
  CLI::App app{"orla_exact_bench: the exact ORLA*'s time to a proved optimum"};
  app.add_option("--n", n, "objects")->check(CLI::Range(1, 100000));
  app.add_option("--density", density, "density D")->check(CLI::Range(0.01, 0.9));
  app.add_option("--instances", instances, "instances per robot")->check(CLI::Range(1, 1000000));
  app.add_option("--time-limit", time_limit, "seconds per run")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "base seed");
  app.add_option("--robots", robot_names, "robots, comma-separated")
      ->delimiter(',')
      ->check(CLI::IsMember({"stationary", "mobile"}));
  app.add_option("--option", options, "a further ORLA* option key=value (repeatable)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::vector<RobotType> robots;
  for (const std::string& r : robot_names) robots.push_back(parseRobotType(r, "--robots"));
  std::printf("# orla_exact_bench: n=%d D=%.2f, %d instances, time limit %.1f s, base seed %llu\n",
              n, density, instances, time_limit, static_cast<unsigned long long>(seed));
  std::printf("# cost in m on a 1 m table with MC = 0.001 = thousands of the papers' units\n");
  std::printf("%-10s %4s %9s %7s %10s %9s %9s %9s %10s\n", "robot", "inst", "time_s", "proved",
              "gap", "cost", "sampled", "ratio", "expanded");
  for (RobotType robot : robots) {
    std::vector<double> times, gaps, ratios;
    int proved = 0, solved = 0;
    for (int k = 0; k < instances; ++k) {
      GeneratorDef def;
      def.objects = n;
      def.density = density;
      def.robot = robot;
      Rng gen(deriveSeed(seed, static_cast<std::uint64_t>(n * 1000 + k)));
      const Instance inst = generateInstance(def, gen);
      auto run = [&](const std::vector<std::string>& opts, double limit) {
        Rng rng(deriveSeed(seed + 1, static_cast<std::uint64_t>(n * 1000 + k)));
        const Plan p = tabletopPlanners()
                           .create("orla", opts)
                           ->solve(inst, Termination::timeLimit(limit), rng);
        if (p.status == SolveStatus::kSolved) {
          const ValidationResult v = validatePlan(inst, p.actions);
          if (!v.valid || v.cost.total != p.cost.total) {
            std::fprintf(stderr, "orla: invalid plan on instance %d: %s\n", k, v.reason.c_str());
            std::exit(1);
          }
        }
        return p;
      };
      const Plan exact = run(options, time_limit);
      const Plan sampled = run({}, time_limit);
      times.push_back(exact.stats.planning_time_s);
      const bool ok = exact.status == SolveStatus::kSolved;
      const bool opt = ok && exact.stats.optimal.value_or(false);
      solved += ok;
      proved += opt;
      const double gap = counter(exact, "optimality_gap");
      const double ratio =
          ok && sampled.status == SolveStatus::kSolved ? exact.cost.total / sampled.cost.total : 0;
      if (ok) gaps.push_back(gap);
      if (ratio > 0) ratios.push_back(ratio);
      std::printf("%-10s %4d %9.2f %7s %10.5f %9.4f %9.4f %9.4f %10.0f\n", robotTypeName(robot), k,
                  exact.stats.planning_time_s, opt ? "yes" : (ok ? "no" : "noplan"), gap,
                  ok ? exact.cost.total : 0,
                  sampled.status == SolveStatus::kSolved ? sampled.cost.total : 0, ratio,
                  counter(exact, "expanded"));
      std::fflush(stdout);
    }
    std::printf(
        "# %s: time median %.2f s, max %.2f s; proved optimal %d/%d, solved %d/%d; median gap "
        "%.5f; "
        "median exact/sampled cost %.4f\n",
        robotTypeName(robot), median(times), *std::max_element(times.begin(), times.end()), proved,
        instances, solved, instances, median(gaps), median(ratios));
    std::fflush(stdout);
  }
  return 0;
}
