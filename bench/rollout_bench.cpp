// Executed accuracy under perturbation (issue 14): TRLB plans of the default scene for both
// robots, rolled out open loop and closed loop (observing pixels) at grasp offsets of 0, 1, 2, 3
// and 5 mm and start-pose errors of 5 and 10 mm against a 5 mm tolerance; prints success rate,
// goal-error percentiles, the episodes with a disturbed object, and corrections and re-plans
// per episode. Usage: rollout_bench [EPISODES (default 20)] [JOBS (default 2)] [open|closed|both
// (default both)]; "episode s" sums the episodes' wall clock.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "rearrange/common/json_reader.h"
#include "rearrange/common/termination.h"
#include "rearrange/render/pixel_observer.h"
#include "rearrange/sim/rollout.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/planner.h"

namespace tt = rearrange::tabletop;
using rearrange::Json;

int main(int argc, char** argv) {
  const int episodes = argc > 1 ? std::atoi(argv[1]) : 20;
  const int jobs = argc > 2 ? std::atoi(argv[2]) : 2;
  const std::string loops = argc > 3 ? argv[3] : "both";
  if (episodes < 1 || jobs < 1 || (loops != "open" && loops != "closed" && loops != "both")) {
    std::fprintf(stderr, "usage: rollout_bench [EPISODES >= 1] [JOBS >= 1] [open|closed|both]\n");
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
  std::printf("%-10s %-6s %-12s %8s %9s %9s %9s %9s %7s %7s %9s\n", "robot", "loop", "perturbation", "success",
              "p50 mm", "p95 mm", "max mm", "disturbed", "corr/ep", "repl/ep", "episode s");
  for (const char* robot : {"stationary", "mobile"}) {
    Json j = rearrange::readJsonFile(std::string(REARRANGE_SCENES) + "/default.json");
    j["robot"]["type"] = robot;
    const tt::Instance inst = tt::instanceFromJson(j);
    auto planner = tt::tabletopPlanners().create("trlb", {});
    rearrange::Rng rng(1);
    const tt::Plan plan = planner->solve(inst, rearrange::Termination::timeLimit(60.0), rng);
    for (const Row& row : rows)
     for (const bool closed : {false, true}) {
      if ((closed && loops == "open") || (!closed && loops == "closed")) continue;
      rearrange::sim::SimConfig cfg;
      cfg.tolerance_mm = 5;
      cfg.perturbation = row.p;
      if (closed) {
        cfg.closed_loop = rearrange::sim::ClosedLoopDef{};
        rearrange::render::usePixelEyes(cfg, inst);
      }
      rearrange::sim::RolloutDef def;
      def.episodes = episodes;
      def.jobs = jobs;
      def.seed = 1;
      const std::vector<Json> reports = rearrange::sim::rolloutTabletop(inst, plan, cfg, def);
      double wall = 0;
      int disturbed = 0;
      for (const Json& r : reports) {
        wall += r.value("wall_time_s", 0.0);
        bool any = false;
        for (const Json& o : r.value("objects", Json::array())) any = any || o.value("disturbed", false);
        disturbed += any ? 1 : 0;
      }
      const Json s = rearrange::sim::rolloutSummary(reports, "tabletop", "max_goal_error_mm", wall);
      const Json& e = s["max_goal_error_mm"];
      const auto perEpisode = [&](const char* key) { return s.contains(key) ? s[key]["per_episode"].get<double>() : 0.0; };
      std::printf("%-10s %-6s %-12s %7.0f%% %9.2f %9.2f %9.2f %9d %7.2f %7.2f %9.1f\n", robot, closed ? "closed" : "open",
                  row.name, 100 * s["success_rate"].get<double>(), e["p50"].get<double>(), e["p95"].get<double>(),
                  e["max"].get<double>(), disturbed, perEpisode("corrections"), perEpisode("replans"), wall);
      std::fflush(stdout);
    }
  }
  return 0;
}
