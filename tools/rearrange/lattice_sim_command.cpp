// lattice simulate: executes a lattice plan in Bullet with the KR5 arm and the k-buffer cup
// tool, and reports per cell which object really ends up there (sim/lattice_executor.h).
#include <algorithm>
#include <iostream>
#include <optional>

#include "args.h"
#include "evidence_options.h"
#include "commands.h"
#include "rearrange/common/input_error.h"
#include "rearrange/lattice/io.h"
#include "rearrange/render/simulation_report.h"

namespace rearrange::cli {
namespace lat = rearrange::lattice;

int latticeSimulateCommand(const ArgList& argv) {
  const std::string usage =
      "rearrange lattice simulate INSTANCE PLAN [-o REPORT] [--tolerance MM] [--cell-size M]\n"
      "                           [--time-limit SEC]\n"
      "                           [--render DIR [evidence flags] [camera flags]]\n"
      "  Executes PLAN in a fresh Bullet world: a tray of rows x cols cells with low walls, one\n"
      "  cylinder per cell, and the KUKA KR5 at the middle of the tray's y = 0 side carrying k + 1\n"
      "  suction cups in a ring (k buffers and the swap slot), each lowered on its own stroke.\n"
      "  Writes a JSON report: success, cells (expected, found, position_error_mm, correct),\n"
      "  operations (cups used, sim_time_s), failures (operation, kind, message), sim_time_s,\n"
      "  wall_time_s. Defaults: --tolerance 5 (mm, world) --cell-size min(0.05, 0.4 / max(R, C)) m\n"
      "  --time-limit 600 (s of wall clock for the whole run; when it runs out nothing is written\n"
      "  and the exit code is 1).\n"
      "  --render DIR writes start.png, goal.png, op_NNN.png after every operation, final.png and\n"
      "  animation.gif (animation.mp4 with ffmpeg), and adds image_check: the object in every cell\n"
      "  located from an ID render beside the physics answer, disagreements above 1 mm flagged.\n"
      "  --id-resolution is in pixels per world mm (default 2).\n" +
      std::string(kEvidenceUsage) + kCameraUsage + "  Exit 0 success, 1 execution failed or out of time, 2 bad input.";
  std::vector<std::string> valued = {"-o", "--tolerance", "--cell-size", "--time-limit"};
  valued.insert(valued.end(), kEvidenceFlags.begin(), kEvidenceFlags.end());
  Args a(argv, valued);
  if (a.help()) {
    std::cout << usage << "\n";
    return 0;
  }
  a.requirePositional(2, 2, usage);
  sim::LatticeSimConfig cfg;
  cfg.tolerance_mm = a.number("--tolerance", cfg.tolerance_mm);
  if (!(cfg.tolerance_mm > 0)) throw InputError("--tolerance: must be positive, got " + a.text("--tolerance", ""));
  cfg.cell_size = a.number("--cell-size", 0.0);
  if (a.has("--cell-size") && !(cfg.cell_size > 0 && cfg.cell_size <= 0.2))
    throw InputError("--cell-size: must be in (0, 0.2] m, got " + a.text("--cell-size", ""));
  cfg.time_limit_s = a.number("--time-limit", 600.0);
  if (!(cfg.time_limit_s > 0)) throw InputError("--time-limit: must be positive, got " + a.text("--time-limit", ""));
  const lat::Instance inst = lat::readInstanceFile(a.positional()[0]);
  const lat::Plan plan = lat::readPlanFile(a.positional()[1]);

  const render::EvidenceDef evidence_defaults = render::latticeEvidenceDefaults();
  const std::optional<render::EvidenceDef> evidence = evidenceDef(a, evidence_defaults);
  const render::LatticeSimulation simulation = render::simulateLattice(inst, plan, cfg, evidence);
  const sim::LatticeSimReport& report = simulation.report;
  const std::optional<render::LatticeImageCheck>& image_check = simulation.image_check;
  if (report.timed_out) {
    std::cerr << "lattice simulate: stopped after " << report.operations.size() << " of "
              << plan.operations.size() << " operations: the time limit of " << cfg.time_limit_s
              << " s (--time-limit) ran out; no report written\n";
    return 1;
  }
  emit(lat::toText(simulation.json), a.text("-o", ""));
  int correct = 0;
  for (const auto& c : report.cells) correct += c.correct ? 1 : 0;
  std::cerr << "lattice simulate: " << (report.success ? "success" : "FAILED") << ", " << report.operations.size()
            << " operations, " << correct << "/" << report.cells.size() << " cells correct, max position error "
            << report.max_position_error_mm << " mm, " << report.failures.size() << " failures, " << report.sim_time_s
            << " s simulated in " << report.wall_time_s << " s";
  if (image_check)
    std::cerr << "; from pixels: " << (image_check->success ? "success" : "FAILED") << ", max disagreement "
              << image_check->max_disagreement_mm << " mm" << (image_check->flagged.empty() ? "" : " (FLAGGED)");
  std::cerr << "\n";
  return report.success ? 0 : 1;
}

}  // namespace rearrange::cli
