#include "rearrange/render/simulation_report.h"

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "rearrange/common/input_error.h"
#include "rearrange/render/evidence_index.h"
#include "rearrange/render/image_limits.h"
#include "rearrange/render/replay.h"
#include "rearrange/render/pixel_observer.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/sim/lattice_tool.h"

namespace rearrange::render {
namespace {

// "FLAG: must be in [lo, hi]UNIT, got V" unless lo <= v <= hi (NaN fails)
void requireIn(double v, double lo, double hi, const char* flag, const char* unit = "") {
  if (!(v >= lo && v <= hi))
    throw InputError(std::string(flag) + ": must be in [" + Json(lo).dump() + ", " +
                     Json(hi).dump() + "]" + unit + ", got " + Json(v).dump());
}

void requirePositive(double v, const char* flag) {
  if (!(v > 0)) throw InputError(std::string(flag) + ": must be positive, got " + Json(v).dump());
}

EvidenceSnapshot snapshotOf(const sim::World& world, bool with_pedestal, int action) {
  EvidenceSnapshot snap;
  snap.time = world.time();
  snap.action = action;
  for (std::size_t i = 0; i < world.diskCount(); ++i) snap.disks.push_back(world.diskPose(i));
  snap.links = world.robot().linkPoses(world.robotBase(), world.jointPositions());
  if (with_pedestal) snap.pedestal_top = world.robotBase().translation();
  // the path the top views draw: the tool's of a stationary arm; a mobile base's planar joints
  // (x, y: the first two) move its centre in the base frame
  const Eigen::VectorXd q = world.jointPositions();
  snap.path_point = with_pedestal || q.size() < 2 ? world.robot().toolPose(world.robotBase(), q).translation()
                                                  : Eigen::Vector3d(world.robotBase() * Eigen::Vector3d(q[0], q[1], 0));
  return snap;
}

// The observer that records an episode's evidence: the recorder is made at the start (it lives
// from the episode's start to its end, inside the episode), fed every frame and every completed
// action or operation (`placed`), and gives the image check at the end; the caller's observer,
// if any, is called after it. physics_scale: world metres per unit of the image check.
template <typename Recorder, typename Check, typename Make>
sim::SimObserver recording(std::unique_ptr<Recorder>& recorder, std::optional<Check>& check,
                           Make make, void (Recorder::*placed)(int, const EvidenceSnapshot&),
                           bool pedestal, double physics_scale, double tolerance_mm,
                           sim::SimObserver theirs) {
  return [&recorder, &check, make, placed, pedestal, physics_scale, tolerance_mm, theirs](
             sim::SimEvent event, int index, const sim::World& world) {
    const EvidenceSnapshot snap = snapshotOf(world, pedestal, event == sim::SimEvent::kEnd ? -1 : index);
    switch (event) {
      case sim::SimEvent::kStart:
        recorder = make(world);
        recorder->start(snap);
        break;
      case sim::SimEvent::kStep:
        recorder->frame(snap);
        break;
      case sim::SimEvent::kPlaced:
        ((*recorder).*placed)(index, snap);
        break;
      case sim::SimEvent::kEnd: {
        std::vector<Eigen::Vector2d> physics;
        for (const auto& p : snap.disks)
          physics.push_back(p.translation().head<2>() / physics_scale);
        check = recorder->finish(snap, physics, tolerance_mm);
        break;
      }
    }
    if (theirs) theirs(event, index, world);
  };
}

// The report with image_check and the evidence written, when there is evidence; then the
// folder's index.html, from that report.
template <typename Check, typename Recorder>
void addEvidence(Json& report, const std::optional<Check>& check,
                 const std::unique_ptr<Recorder>& recorder, const std::string& directory) {
  if (!check) return;
  report["image_check"] = imageCheckToJson(*check);
  std::vector<std::string> written = recorder ? recorder->written() : std::vector<std::string>{};
  written.push_back((std::filesystem::path(directory) / "index.html").string());
  report["evidence"] = written;
  // which GL drew it (--gl auto picks at run time)
  if (recorder)
    report["gl"] = {{"backend", glBackendName(recorder->renderer().backend())},
                    {"renderer", recorder->renderer().description()}};
  writeEvidenceIndex(directory, report);
}

}  // namespace

void checkSimConfig(const sim::SimConfig& c) {
  requirePositive(c.tolerance_mm, "--tolerance");
  requireIn(c.world_scale, 1e-3, 100, "--world-scale", " world metres per instance unit");
  if (!(c.disk_height > 0 && c.disk_height <= 10))
    throw InputError("--disk-height: must be in (0, 10] instance units, got " +
                     Json(c.disk_height).dump());
  if (!c.closed_loop) return;
  const sim::ClosedLoopDef& l = *c.closed_loop;
  if (!(l.correct_mm < 0 || (l.correct_mm > 0 && std::isfinite(l.correct_mm))))
    throw InputError("--correct-mm: must be positive, got " + Json(l.correct_mm).dump());
  const auto count = [](int v, const char* flag) {
    if (v < 0 || v > 1000) throw InputError(std::string(flag) + ": must be in [0, 1000], got " + std::to_string(v));
  };
  count(l.max_corrections, "--max-corrections");
  count(l.max_replans, "--max-replans");
  count(l.place_adjustments, "--place-adjustments");
  try {
    tabletop::tabletopPlanners().get(l.replan_planner);
  } catch (const InputError& e) {
    // the registry names --planner; this is the re-planner's flag
    throw InputError("--replan-" + std::string(e.what()).substr(2));
  }
  requireIn(l.replan_time_limit_s, 1e-3, 3600, "--replan-time-limit", " s");
}

void checkLatticeSimConfig(const sim::LatticeSimConfig& c) {
  requirePositive(c.tolerance_mm, "--tolerance");
  // 0: the tray's default size
  if (!(c.cell_size == 0 || (c.cell_size > 0 && c.cell_size <= 0.2)))
    throw InputError("--cell-size: must be in (0, 0.2] m, got " + Json(c.cell_size).dump());
  if (!(c.time_limit_s >= 0))
    throw InputError("--time-limit: must be positive (0: none), got " +
                     Json(c.time_limit_s).dump());
}

void checkEvidenceDef(const EvidenceDef& d) {
  if (d.width < 16 || d.width > kMaxImageSide || d.height < 16 || d.height > kMaxImageSide)
    throw InputError("--width/--height: must be between 16 and " + std::to_string(kMaxImageSide) +
                     " pixels (the limit per side)");
  // top frames take their height from the table: EvidenceFiles checks them once it is known
  if (!d.top_frames) requireImageSize(d.width, d.height, "--width/--height");
  if (!(d.fps > 0 && d.fps <= 60))
    throw InputError("--fps: must be in (0, 60], got " + Json(d.fps).dump());
  checkSpeedup(d.speedup);
  requireIn(d.id_px_per_mm, 1, 8, "--id-resolution", " pixels per mm");
  checkOrbitView(d.camera);
  if (d.replay) requireThreeJs();
}

void checkOrbitView(const OrbitView& v) {
  requireIn(v.azimuth_deg, -360, 360, "--azimuth");
  requireIn(v.elevation_deg, 1, 89, "--elevation");
  requireIn(v.distance, 0.5, 100, "--distance");
  requireIn(v.fov_y_deg, 5, 150, "--fov");
}

EvidenceDef latticeEvidenceDefaults() {
  EvidenceDef d;
  d.id_px_per_mm = 2.0;
  d.camera = latticeDefaultView();
  return d;
}

Json imageCheckToJson(const ImageCheck& c) {
  Json objects = Json::array();
  for (const auto& o : c.objects)
    objects.push_back({{"id", o.id},
                       {"seen", o.seen},
                       {"position", {o.position.x(), o.position.y()}},
                       {"goal_error_mm", o.seen ? Json(o.goal_error_mm) : Json(nullptr)},
                       {"disagreement_mm", o.disagreement_mm}});
  return {{"success", c.success},
          {"max_goal_error_mm", c.max_goal_error_mm},
          {"max_disagreement_mm", c.max_disagreement_mm},
          {"flagged", c.flagged},
          {"px_per_mm", c.px_per_mm},
          {"objects", objects}};
}

Json imageCheckToJson(const LatticeImageCheck& c) {
  Json cells = Json::array();
  for (const auto& r : c.cells)
    cells.push_back(
        {{"cell", r.cell},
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

TabletopSimulation simulateTabletop(const tabletop::Instance& inst, const tabletop::Plan& plan,
                                    sim::SimConfig cfg,
                                    const std::optional<EvidenceDef>& evidence, GlBackend gl) {
  checkSimConfig(cfg);
  if (evidence) checkEvidenceDef(*evidence);
  cfg = sim::scaledFor(inst, std::move(cfg));  // an instance with reach: its world scale
  usePixelEyes(cfg, inst, evidence ? evidence->id_px_per_mm : 1.0, evidence ? evidence->gl : gl);
  TabletopSimulation out;
  std::unique_ptr<EvidenceRecorder> recorder;
  if (evidence) {
    const auto make = [&](const sim::World& world) {
      auto r = std::make_unique<EvidenceRecorder>(inst, cfg.world_scale, world.definition().disk_height,
                                                  world.robot(), *evidence);
      r->setActionLabels(actionLabels(inst, plan.actions));
      return r;
    };
    cfg.observer_period_s = 1.0 / evidence->fps;
    cfg.observer = recording(recorder, out.image_check, make, &EvidenceRecorder::placed,
                             inst.robot().type == tabletop::RobotType::kStationary, cfg.world_scale,
                             cfg.tolerance_mm, std::move(cfg.observer));
  }
  out.report = sim::simulatePlan(inst, plan, cfg);
  out.json = sim::reportToJson(out.report);
  if (evidence) addEvidence(out.json, out.image_check, recorder, evidence->directory);
  return out;
}

LatticeSimulation simulateLattice(const lattice::Instance& inst, const lattice::Plan& plan,
                                  sim::LatticeSimConfig cfg,
                                  const std::optional<EvidenceDef>& evidence) {
  checkLatticeSimConfig(cfg);
  if (evidence) checkEvidenceDef(*evidence);
  LatticeSimulation out;
  const sim::LatticeTray tray = sim::LatticeTray::sized(inst.rows(), inst.cols(), cfg.cell_size);
  std::unique_ptr<LatticeEvidenceRecorder> recorder;
  if (evidence) {
    const auto make = [&](const sim::World& world) {
      auto r = std::make_unique<LatticeEvidenceRecorder>(latticeScene(inst, tray), world.robot(), *evidence);
      r->setActionLabels(operationLabels(plan.operations));
      return r;
    };
    cfg.observer_period_s = 1.0 / evidence->fps;
    cfg.observer = recording(recorder, out.image_check, make, &LatticeEvidenceRecorder::operation,
                             true, 1.0, cfg.tolerance_mm, std::move(cfg.observer));
  }
  out.report = sim::simulateLatticePlan(inst, plan, cfg);
  if (out.report.timed_out) return out;
  out.json = sim::latticeReportToJson(out.report);
  if (evidence) addEvidence(out.json, out.image_check, recorder, evidence->directory);
  return out;
}

}  // namespace rearrange::render
