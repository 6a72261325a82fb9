// lattice simulate: executes a lattice plan in Bullet with the KR5 arm and the k-buffer cup
// tool, and reports per cell which object really ends up there (sim/lattice_executor.h).
#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>

#include "args.h"
#include "evidence_options.h"
#include "commands.h"
#include "rearrange/common/input_error.h"
#include "rearrange/lattice/io.h"
#include "rearrange/render/lattice_evidence.h"
#include "rearrange/sim/lattice_executor.h"

namespace rearrange::cli {
namespace lat = rearrange::lattice;

namespace {

render::LatticeScene sceneOf(const lat::Instance& inst, const sim::LatticeTray& tray) {
  render::LatticeScene s;
  s.rows = tray.rows;
  s.cols = tray.cols;
  s.cell = tray.cell;
  s.object_radius = tray.object_radius;
  s.object_height = tray.object_height;
  for (int c = 1; c <= inst.cells(); ++c) {
    s.cell_centres.push_back(tray.cellCentre(c));
    s.goal.push_back(inst.goalObject(c));
  }
  for (const sim::StaticBox& w : tray.walls()) s.walls.push_back({w.centre, w.size});
  return s;
}

Json imageCheckToJson(const render::LatticeImageCheck& c) {
  Json cells = Json::array();
  for (const auto& r : c.cells)
    cells.push_back({{"cell", r.cell},
                     {"found", r.found == 0 ? Json(nullptr) : Json(r.found)},
                     {"position_error_mm", r.found == 0 ? Json(nullptr) : Json(r.position_error_mm)},
                     {"physics_found", r.physics_found == 0 ? Json(nullptr) : Json(r.physics_found)},
                     {"disagreement_mm", r.disagreement_mm},
                     {"agrees", r.agrees}});
  return {{"success", c.success},
          {"max_position_error_mm", c.max_position_error_mm},
          {"max_disagreement_mm", c.max_disagreement_mm},
          {"flagged", c.flagged},
          {"px_per_mm", c.px_per_mm},
          {"cells", cells}};
}

}  // namespace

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

  render::EvidenceDef evidence_defaults;
  evidence_defaults.id_px_per_mm = 2.0;
  evidence_defaults.camera = render::latticeDefaultView();
  const std::optional<render::EvidenceDef> evidence = evidenceDef(a, evidence_defaults);
  const sim::LatticeTray tray = sim::LatticeTray::sized(inst.rows(), inst.cols(), cfg.cell_size);
  std::unique_ptr<render::LatticeEvidenceRecorder> recorder;
  std::optional<render::LatticeImageCheck> image_check;
  if (evidence) {
    cfg.observer_period_s = 1.0 / evidence->fps;
    cfg.observer = [&](sim::SimEvent event, int op, const sim::World& world) {
      render::EvidenceSnapshot snap;
      snap.time = world.time();
      for (std::size_t i = 0; i < world.diskCount(); ++i) snap.disks.push_back(world.diskPose(i));
      snap.links = world.robot().linkPoses(world.robotBase(), world.jointPositions());
      snap.pedestal_top = world.robotBase().translation();
      switch (event) {
        case sim::SimEvent::kStart:
          recorder = std::make_unique<render::LatticeEvidenceRecorder>(sceneOf(inst, tray), world.robot(), *evidence);
          recorder->start(snap);
          break;
        case sim::SimEvent::kStep: recorder->frame(snap); break;
        case sim::SimEvent::kPlaced: recorder->operation(op, snap); break;
        case sim::SimEvent::kEnd: {
          std::vector<Eigen::Vector2d> physics;
          for (const auto& p : snap.disks) physics.push_back(p.translation().head<2>());
          image_check = recorder->finish(snap, physics, cfg.tolerance_mm);
          break;
        }
      }
    };
  }
  const sim::LatticeSimReport report = sim::simulateLatticePlan(inst, plan, cfg);
  if (report.timed_out) {
    recorder.reset();
    std::cerr << "lattice simulate: stopped after " << report.operations.size() << " of "
              << plan.operations.size() << " operations: the time limit of " << cfg.time_limit_s
              << " s (--time-limit) ran out; no report written\n";
    return 1;
  }
  Json out = sim::latticeReportToJson(report);
  if (image_check) {
    out["image_check"] = imageCheckToJson(*image_check);
    out["evidence"] = recorder ? recorder->written() : std::vector<std::string>{};
  }
  recorder.reset();
  emit(lat::toText(out), a.text("-o", ""));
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
