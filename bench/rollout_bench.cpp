// Open-loop executed accuracy under perturbation (issue 14): TRLB plans of the default scene
// for both robots, rolled out at grasp offsets of 0, 1, 2, 3 and 5 mm and start-pose errors of
// 5 and 10 mm against a 5 mm tolerance; prints success rate and goal-error percentiles.
// Usage: rollout_bench [EPISODES (default 20)] [JOBS (default 2)]; "episode s" sums the
// episodes' wall clock. Closed loop joins the table when it exists.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "rearrange/common/json_reader.h"
#include "rearrange/common/termination.h"
#include "rearrange/sim/rollout.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/planner.h"

namespace tt = rearrange::tabletop;
using rearrange::Json;

int main(int argc, char** argv) {
  const int episodes = argc > 1 ? std::atoi(argv[1]) : 20;
  const int jobs = argc > 2 ? std::atoi(argv[2]) : 2;
  if (episodes < 1 || jobs < 1) {
    std::fprintf(stderr, "usage: rollout_bench [EPISODES >= 1] [JOBS >= 1]\n");
    return 2;
  }
  struct Row {
    const char* name;
    rearrange::sim::Perturbation p;
  };
  std::vector<Row> rows;
  for (double g : {0.0, 1.0, 2.0, 3.0, 5.0}) {
    rearrange::sim::Perturbation p;
    p.grasp_offset_mm = g;
    rows.push_back({g == 0 ? "grasp 0 mm" : g == 1 ? "grasp 1 mm" : g == 2 ? "grasp 2 mm" : g == 3 ? "grasp 3 mm" : "grasp 5 mm", p});
  }
  for (double s : {5.0, 10.0}) {
    rearrange::sim::Perturbation p;
    p.start_pose_mm = s;
    rows.push_back({s == 5 ? "start 5 mm" : "start 10 mm", p});
  }
  std::printf("%-10s %-12s %8s %9s %9s %9s %8s\n", "robot", "perturbation", "success", "p50 mm", "p95 mm", "max mm",
              "episode s");
  for (const char* robot : {"stationary", "mobile"}) {
    Json j = rearrange::readJsonFile(std::string(REARRANGE_SCENES) + "/default.json");
    j["robot"]["type"] = robot;
    const tt::Instance inst = tt::instanceFromJson(j);
    auto planner = tt::tabletopPlanners().create("trlb", {});
    rearrange::Rng rng(1);
    const tt::Plan plan = planner->solve(inst, rearrange::Termination::timeLimit(60.0), rng);
    for (const Row& row : rows) {
      rearrange::sim::SimConfig cfg;
      cfg.tolerance_mm = 5;
      cfg.perturbation = row.p;
      rearrange::sim::RolloutDef def;
      def.episodes = episodes;
      def.jobs = jobs;
      def.seed = 1;
      const std::vector<Json> reports = rearrange::sim::rolloutTabletop(inst, plan, cfg, def);
      double wall = 0;
      for (const Json& r : reports) wall += r.value("wall_time_s", 0.0);
      const Json s = rearrange::sim::rolloutSummary(reports, "tabletop", "max_goal_error_mm", wall);
      const Json& e = s["max_goal_error_mm"];
      std::printf("%-10s %-12s %7.0f%% %9.2f %9.2f %9.2f %8.1f\n", robot, row.name, 100 * s["success_rate"].get<double>(),
                  e["p50"].get<double>(), e["p95"].get<double>(), e["max"].get<double>(), wall);
      std::fflush(stdout);
    }
  }
  return 0;
}
