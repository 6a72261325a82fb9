// simulate: executes a tabletop plan in Bullet with the instance's robot and reports where the
// objects end up (sim/executor.h).
#include <algorithm>
#include <iostream>
#include <optional>

#include "args.h"
#include "evidence_options.h"
#include "commands.h"
#include "rearrange/common/input_error.h"
#include "rearrange/render/simulation_report.h"
#include "rearrange/tabletop/io.h"

namespace rearrange::cli {
namespace tt = rearrange::tabletop;

int simulateCommand(const ArgList& argv) {
  const std::string usage =
      "rearrange simulate INSTANCE PLAN [-o REPORT] [--tolerance MM] [--world-scale S]\n"
      "                   [--disk-height H] [--render DIR [--width PX] [--height PX] [--fps F]\n"
      "                   [--id-resolution PX_PER_MM] [--view perspective|top] [camera flags]]\n"
      "  Executes PLAN with the instance's robot (stationary: KUKA KR5 arm at the middle of the\n"
      "  y = 0 side; mobile: the KR5 on a base driving around the table) in a fresh Bullet world\n"
      "  and writes a JSON report: success, max_goal_error_mm, objects, ee_path_m, base_path_m,\n"
      "  model_travel, sim_time_s, wall_time_s, failures. Lengths are instance units.\n"
      "  Defaults: --tolerance 5 (mm) --world-scale 0.4 (world metres per instance unit)\n"
      "  --disk-height 0.04 (instance units).\n"
      "  --render DIR writes start.png, goal.png, place_NNN.png after every place, final.png and\n"
      "  animation.gif, and adds image_check to the report: every object located from an ID render\n"
      "  (unlit unique colours, orthographic, robot hidden), its goal error and its disagreement with\n"
      "  the physics position (flagged above 1 mm); --id-resolution is in pixels per instance mm\n"
      "  (default 1).\n" +
      std::string(kEvidenceUsage) + kCameraUsage + "  Exit 0 success, 1 execution failed, 2 bad input.";
  std::vector<std::string> valued = {"-o", "--tolerance", "--world-scale", "--disk-height"};
  valued.insert(valued.end(), kEvidenceFlags.begin(), kEvidenceFlags.end());
  Args a(argv, valued);
  if (a.help()) {
    std::cout << usage << "\n";
    return 0;
  }
  a.requirePositional(2, 2, usage);
  sim::SimConfig cfg;
  cfg.tolerance_mm = a.number("--tolerance", cfg.tolerance_mm);
  if (!(cfg.tolerance_mm > 0)) throw InputError("--tolerance: must be positive, got " + a.text("--tolerance", ""));
  cfg.world_scale = a.number("--world-scale", cfg.world_scale);
  if (!(cfg.world_scale >= 1e-3 && cfg.world_scale <= 100))
    throw InputError("--world-scale: must be in [0.001, 100] world metres per instance unit, got " +
                     a.text("--world-scale", ""));
  cfg.disk_height = a.number("--disk-height", cfg.disk_height);
  if (!(cfg.disk_height > 0 && cfg.disk_height <= 10))
    throw InputError("--disk-height: must be in (0, 10] instance units, got " + a.text("--disk-height", ""));
  const tt::Instance inst = tt::readInstanceFile(a.positional()[0]);
  const tt::Plan plan = tt::readPlanFile(a.positional()[1]);

  const std::optional<render::EvidenceDef> evidence = evidenceDef(a);
  const render::TabletopSimulation simulation = render::simulateTabletop(inst, plan, cfg, evidence);
  const sim::SimReport& report = simulation.report;
  const std::optional<render::ImageCheck>& image_check = simulation.image_check;
  emit(tt::toText(simulation.json), a.text("-o", ""));
  std::cerr << "simulate: " << (report.success ? "success" : "FAILED") << ", " << report.actions.size()
            << " actions, max goal error " << report.max_goal_error_mm << " mm, " << report.failures.size()
            << " failures, " << report.sim_time_s << " s simulated in " << report.wall_time_s << " s";
  if (image_check)
    std::cerr << "; from pixels: " << (image_check->success ? "success" : "FAILED") << ", max goal error "
              << image_check->max_goal_error_mm << " mm, max disagreement with physics "
              << image_check->max_disagreement_mm << " mm" << (image_check->flagged.empty() ? "" : " (FLAGGED)");
  std::cerr << "\n";
  return report.success ? 0 : 1;
}

}  // namespace rearrange::cli
