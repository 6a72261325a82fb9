// simulate: executes a tabletop plan in Bullet with the instance's robot and reports where the
// objects end up (sim/executor.h).
#include <iostream>

#include "args.h"
#include "commands.h"
#include "rearrange/common/input_error.h"
#include "rearrange/sim/executor.h"
#include "rearrange/tabletop/io.h"

namespace rearrange::cli {
namespace tt = rearrange::tabletop;

int simulateCommand(const ArgList& argv) {
  const char* usage =
      "rearrange simulate INSTANCE PLAN [-o REPORT] [--tolerance MM] [--world-scale S]\n"
      "                   [--disk-height H]\n"
      "  Executes PLAN with the instance's robot (stationary: KUKA KR5 arm at the middle of the\n"
      "  y = 0 side; mobile: the KR5 on a base driving around the table) in a fresh Bullet world\n"
      "  and writes a JSON report: success, max_goal_error_mm, objects, ee_path_m, base_path_m,\n"
      "  model_travel, sim_time_s, wall_time_s, failures. Lengths are instance units.\n"
      "  Defaults: --tolerance 5 (mm) --world-scale 0.4 (world metres per instance unit)\n"
      "  --disk-height 0.04 (instance units).\n"
      "  Exit 0 success, 1 execution failed, 2 bad input.";
  Args a(argv, {"-o", "--tolerance", "--world-scale", "--disk-height"});
  if (a.help()) {
    std::cout << usage << "\n";
    return 0;
  }
  a.requirePositional(2, 2, usage);
  sim::SimConfig cfg;
  cfg.tolerance_mm = a.number("--tolerance", cfg.tolerance_mm);
  if (!(cfg.tolerance_mm > 0)) throw InputError("--tolerance: must be positive, got " + a.text("--tolerance", ""));
  cfg.world_scale = a.number("--world-scale", cfg.world_scale);
  if (!(cfg.world_scale > 0)) throw InputError("--world-scale: must be positive, got " + a.text("--world-scale", ""));
  cfg.disk_height = a.number("--disk-height", cfg.disk_height);
  if (!(cfg.disk_height > 0)) throw InputError("--disk-height: must be positive, got " + a.text("--disk-height", ""));
  const tt::Instance inst = tt::readInstanceFile(a.positional()[0]);
  const tt::Plan plan = tt::readPlanFile(a.positional()[1]);
  const sim::SimReport report = sim::simulatePlan(inst, plan, cfg);
  emit(tt::toText(sim::reportToJson(report)), a.text("-o", ""));
  std::cerr << "simulate: " << (report.success ? "success" : "FAILED") << ", " << report.actions.size()
            << " actions, max goal error " << report.max_goal_error_mm << " mm, " << report.failures.size()
            << " failures, " << report.sim_time_s << " s simulated in " << report.wall_time_s << " s\n";
  return report.success ? 0 : 1;
}

}  // namespace rearrange::cli
