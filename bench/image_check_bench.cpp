// Image vs physics: over the executed-accuracy regression scenes (both robots, n = 5-15,
// D = 0.2-0.3, seeds 1-3, TRLB plans), every final state is read back from an ID render and each
// object's pixel centroid compared with the physics engine's position. Prints one row per
// episode and the maximum and median disagreement per ID resolution. Issue 5's goal: the maximum
// below 0.5 mm at 1 px per mm. Plain program: prints a table.
// Usage: image_check_bench [--quick]  (--quick: the first 4 scenes of each robot)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <vector>

#include "rearrange/render/image_check.h"
#include "rearrange/sim/executor.h"
#include "support/regression_scenes.h"

namespace tt = rearrange::tabletop;
namespace sim = rearrange::sim;
namespace render = rearrange::render;

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : (v[m - 1] + v[m]) / 2;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const std::vector<double> resolutions = {1.0, 2.0};  // ID render pixels per instance mm
  render::TabletopRenderer renderer;
  std::vector<std::vector<double>> per_object(resolutions.size());
  std::vector<double> worst(resolutions.size(), 0.0);
  double render_ms = 0;
  int renders = 0, episodes = 0, flagged = 0, verdicts_differ = 0;

  std::printf("%-26s %3s %7s %9s %9s", "scene", "ok", "actions", "phys_mm", "pixel_mm");
  for (double r : resolutions) std::printf("  dis@%.0fpx_mm", r);
  std::printf("\n");
  int per_robot = 0;
  tt::RobotType last = tt::RobotType::kStationary;
  for (const auto& scene : rearrange::regression::regressionScenes()) {
    per_robot = scene.robot == last ? per_robot + 1 : 1;
    last = scene.robot;
    if (quick && per_robot > 4) continue;
    const tt::Instance inst = scene.instance();
    const tt::Plan plan = scene.trlbPlan(inst);
    sim::SimConfig cfg;
    std::vector<Eigen::Isometry3d> final_disks;
    double disk_height = 0;
    cfg.observer_period_s = 1e9;  // only the start, the places and the end
    cfg.observer = [&](sim::SimEvent event, int, const sim::World& world) {
      if (event != sim::SimEvent::kEnd) return;
      final_disks.clear();
      for (std::size_t i = 0; i < world.diskCount(); ++i) final_disks.push_back(world.diskPose(i));
      disk_height = world.definition().disk_height;
    };
    const sim::SimReport report = sim::simulatePlan(inst, plan, cfg);
    std::vector<Eigen::Vector2d> physics;
    for (const auto& o : report.objects) physics.push_back(o.final.head<2>());
    std::printf("%-26s %3s %7zu %9.3f", scene.name().c_str(), report.success ? "yes" : "no", plan.actions.size(),
                report.max_goal_error_mm);
    for (std::size_t k = 0; k < resolutions.size(); ++k) {
      render::ImageCheckDef def;
      def.px_per_mm = resolutions[k];
      def.tolerance_mm = cfg.tolerance_mm;
      const auto t0 = std::chrono::steady_clock::now();
      const render::ImageCheck check =
          render::checkFromPixels(renderer, inst, cfg.world_scale, disk_height, final_disks, physics, def);
      render_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      ++renders;
      if (k == 0) {
        std::printf(" %9.3f", check.max_goal_error_mm);
        flagged += static_cast<int>(check.flagged.size());
        verdicts_differ += check.success != report.success;
      }
      for (const auto& o : check.objects) per_object[k].push_back(o.disagreement_mm);
      worst[k] = std::max(worst[k], check.max_disagreement_mm);
      std::printf("  %11.3f", check.max_disagreement_mm);
    }
    std::printf("\n");
    ++episodes;
  }
  std::printf("\n%d episodes, %zu objects; verdicts that differ (physics vs pixels): %d; objects flagged (> 1 mm): %d\n",
              episodes, per_object[0].size(), verdicts_differ, flagged);
  for (std::size_t k = 0; k < resolutions.size(); ++k)
    std::printf("ID render %.0f px/mm: image vs physics disagreement max %.3f mm, median %.3f mm%s\n", resolutions[k],
                worst[k], median(per_object[k]), k == 0 ? (worst[k] < 0.5 ? "  (goal < 0.5 mm: met)" : "  (goal < 0.5 mm: MISSED)") : "");
  std::printf("mean ID render + centroid time %.1f ms\n", renders ? render_ms / renders : 0.0);
  return 0;
}
