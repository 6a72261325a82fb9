// Search-planner benchmark after the STRAP paper's Fig. 5: seeded random instances at density D
// on the 1 m table with MC = 0.001 (the papers' 1000-unit table with MC = 1, so a cost in metres
// reads as thousands of the papers' units), both robot types, n objects, each planner with the
// same time limit. Prints one row per (robot, n, planner): solved, mean cost, mean cost / lower
// bound, mean time to first and to best plan, mean planning time. Every plan is re-checked by
// the validator.
//
//   search_bench [--time-limit S] [--instances K] [--density D] [--n 5,7,9] [--seed S]
//                [--planners orla,strap,mcts,trlb,itrlb]
// A planner may carry options after a colon, separated by '+': strap:goal_attempt=false,
// orla:goal_attempt=true (the paper's ablations), strap:buffer_samples=20+refine=false.
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/validator.h"

using namespace rearrange;
using namespace rearrange::tabletop;

int main(int argc, char** argv) {
  double time_limit = 1.0;
  int instances = 5;
  double density = 0.2;
  std::uint64_t seed = 1;
  std::vector<int> sizes = {5, 7, 9};
  std::vector<std::string> planners = {"orla", "strap", "mcts", "trlb", "itrlb"};
  CLI::App app{"search_bench: the search planners after the STRAP paper's Fig. 5"};
  app.add_option("--time-limit", time_limit, "seconds per run")->check(CLI::PositiveNumber);
  app.add_option("--instances", instances, "instances per row")->check(CLI::Range(1, 1000000));
  app.add_option("--density", density, "density D")->check(CLI::Range(0.01, 0.9));
  app.add_option("--n", sizes, "object counts, comma-separated")
      ->delimiter(',')
      ->check(CLI::Range(1, 100000));
  app.add_option("--seed", seed, "base seed");
  app.add_option("--planners", planners, "planners, comma-separated, each NAME[:OPT=V+OPT=V]")
      ->delimiter(',');
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::printf("# search_bench: D=%.2f, %d instances per row, time limit %.3f s, base seed %llu\n",
              density, instances, time_limit, static_cast<unsigned long long>(seed));
  std::printf("# cost in m on a 1 m table with MC = 0.001 = thousands of the papers' units\n");
  std::printf("%-10s %3s %-22s %6s %9s %8s %9s %9s %9s\n", "robot", "n", "planner", "solved", "cost",
              "cost/lb", "first_s", "best_s", "time_s");
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile}) {
    for (int n : sizes) {
      std::vector<Instance> insts;
      for (int k = 0; k < instances; ++k) {
        GeneratorDef def;
        def.objects = n;
        def.density = density;
        def.robot = robot;
        Rng rng(deriveSeed(seed, static_cast<std::uint64_t>(n * 1000 + k)));
        insts.push_back(generateInstance(def, rng));
      }
      for (const std::string& name : planners) {
        int solved = 0;
        double cost = 0, ratio = 0, first = 0, best = 0, total = 0;
        for (int k = 0; k < instances; ++k) {
          Rng rng(deriveSeed(seed + 1, static_cast<std::uint64_t>(n * 1000 + k)));
          const std::size_t colon = name.find(':');
          std::vector<std::string> overrides;
          if (colon != std::string::npos) {
            std::stringstream ss(name.substr(colon + 1));
            for (std::string o; std::getline(ss, o, '+');) overrides.push_back(o);
          }
          auto planner = tabletopPlanners().create(name.substr(0, colon), overrides);
          const Plan p = planner->solve(insts[k], Termination::timeLimit(time_limit), rng);
          total += p.stats.planning_time_s;
          if (p.status != SolveStatus::kSolved) continue;
          const ValidationResult v = validatePlan(insts[k], p.actions);
          if (!v.valid || v.cost.total != p.cost.total) {
            std::fprintf(stderr, "%s: invalid plan on instance %d: %s\n", name.c_str(), k, v.reason.c_str());
            return 1;
          }
          ++solved;
          cost += p.cost.total;
          ratio += p.cost.total / lowerBound(insts[k]);
          first += p.stats.time_to_first_s;
          best += p.stats.time_to_best_s;
        }
        const double s = solved > 0 ? solved : 1;
        std::printf("%-10s %3d %-22s %3d/%-2d %9.3f %8.3f %9.4f %9.4f %9.4f\n", robotTypeName(robot), n,
                    name.c_str(), solved, instances, cost / s, ratio / s, first / s, best / s,
                    total / instances);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
