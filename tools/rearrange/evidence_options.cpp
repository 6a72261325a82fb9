#include "evidence_options.h"

#include "rearrange/render/image_limits.h"

namespace rearrange::cli {

CLI::Validator imageSide() {
  const std::string most = std::to_string(render::kMaxImageSide);
  return numberCheck("16.." + most, "between 16 and " + most + " pixels (the limit per side)",
                     [](double v) { return v >= 16 && v <= render::kMaxImageSide; });
}

void addGlOption(CLI::App& app, std::string& gl) {
  option(app, "--gl", gl, "egl|osmesa|auto", "the GL back end; auto: EGL when it starts, else OSMesa")
      ->check(oneOf({"egl", "osmesa", "auto"}));
}

void addPictureOptions(CLI::App& c, PictureArgs& a) {
  option(c, "-o", a.out, "FILE.png", "write the picture here")->required();
  option(c, "--view", a.view, "VIEW", "from above, or the three-quarter camera")->check(oneOf({"top", "perspective"}));
  option(c, "--width", a.width, "PX", "image width")->check(imageSide());
  option(c, "--height", a.height, "PX", "image height (perspective)")->check(imageSide());
  flag(c, "--plain", a.plain, "the picture alone: no title, legend or labels");
  addGlOption(c, a.gl);
}

void addCameraOptions(CLI::App& app, render::OrbitView& view) {
  const char* group = "Three-quarter camera (the defaults look from above the far side at the robot)";
  option(app, "--azimuth", view.azimuth_deg, "DEG", "about z from +x")->check(closedRange(-360, 360))->group(group);
  option(app, "--elevation", view.elevation_deg, "DEG", "above the table")->check(closedRange(1, 89))->group(group);
  option(app, "--distance", view.distance, "D", "table sizes from the target")
      ->check(closedRange(0.5, 100))
      ->group(group);
  option(app, "--fov", view.fov_y_deg, "DEG", "vertical field of view")->check(closedRange(5, 150))->group(group);
}

void addEvidenceOptions(CLI::App& app, EvidenceArgs& a) {
  const char* group = "Evidence";
  option(app, "--render", a.directory, "DIR", "write images and an animation here, and check them")->group(group);
  option(app, "--width", a.def.width, "PX", "frame width (at most 4096 x 4096 pixels in all)")
      ->check(imageSide())
      ->group(group);
  option(app, "--height", a.def.height, "PX", "frame height")->check(imageSide())->group(group);
  option(app, "--fps", a.def.fps, "F", "animation frames per simulated second")
      ->check(halfOpenRange(0, 60))
      ->group(group);
  option(app, "--speedup", a.def.speedup, "X",
         "animation.gif plays X simulated seconds per second")
      ->check(halfOpenRange(0, 1e6))
      ->default_str("fit into 20 s")
      ->group(group);
  option(app, "--id-resolution", a.def.id_px_per_mm, "PX_PER_MM", "the ID render's resolution")
      ->check(closedRange(1, 8, "pixels per mm"))
      ->group(group);
  option(app, "--view", a.view, "VIEW", "the start, per-step and animation frames; top: from above, --width wide")
      ->check(oneOf({"perspective", "top"}))
      ->group(group);
  flag(app, "--no-replay", a.no_replay, "write no replay.html (the interactive 3D replay)")->group(group);
  addCameraOptions(app, a.def.camera);
  addGlOption(app, a.gl);
}

std::optional<render::EvidenceDef> evidenceDef(const EvidenceArgs& a) {
  if (!a.directory) return std::nullopt;
  render::EvidenceDef def = a.def;
  def.directory = *a.directory;
  def.gl = render::parseGlBackend(a.gl);
  def.top_frames = a.view == "top";
  def.replay = !a.no_replay;
  // top frames take their height from the table: EvidenceFiles checks them once it is known
  if (!def.top_frames) render::requireImageSize(def.width, def.height, "--width/--height");
  return def;
}

void addSimulateOptions(CLI::App& c, sim::SimConfig& cfg) {
  option(c, "--tolerance", cfg.tolerance_mm, "MM", "goal error that still counts as placed")->check(positive());
  option(c, "--world-scale", cfg.world_scale, "S", "the scale of the simulated world")
      ->check(closedRange(0.001, 100, "world metres per instance unit"))
      ->default_str("0.4; with robot.reach: " + Json(cfg.stand_reach).dump() + " / reach")
      // given, it wins over the scale an instance's reach implies
      ->each([&cfg](const std::string&) { cfg.scale_to_reach = false; });
  option(c, "--disk-height", cfg.disk_height, "H", "the disks' height")->check(halfOpenRange(0, 10, "instance units"));
  addRobotDynamicsOption(c, cfg.world);
}

void addRobotDynamicsOption(CLI::App& c, sim::WorldDef& world) {
  choiceOption(
      c, "--robot-dynamics", {"multibody", "kinematic"},
      [&world](const std::string& v) {
        world.robot_dynamics = sim::robotDynamicsFromName(v, "--robot-dynamics");
      },
      sim::robotDynamicsName(world.robot_dynamics),
      "the robot as a motor-driven multibody, or kinematic links at the commanded posture "
      "(faster)");
}

void addLatticeSimulateOptions(CLI::App& c, sim::LatticeSimConfig& cfg, std::optional<double>& cell_size) {
  option(c, "--tolerance", cfg.tolerance_mm, "MM", "position error (world mm) that still counts as correct")
      ->check(positive());
  option(c, "--cell-size", cell_size, "M", "the side of the tray's cells")
      ->check(halfOpenRange(0, 0.2, "m"))
      ->default_str("min(0.05, 0.4 / max(R, C))");
  addRobotDynamicsOption(c, cfg.world);
}

void addPerturbOptions(CLI::App& app, PerturbArgs& a, const std::string& seed_help) {
  const char* group = "Perturbations (docs/formats.md, \"Perturbation files\")";
  option(app, "--perturb", a.file, "FILE", "perturb the execution as this JSON file says")->group(group);
  option(app, "--seed", a.seed, "S", seed_help)->group(group);
}

std::optional<sim::Perturbation> perturbation(const PerturbArgs& a, sim::PerturbationFamily family) {
  if (!a.file) return std::nullopt;
  return sim::readPerturbationFile(*a.file, family);
}

namespace {
const char* const kClosedLoopFlags[] = {"--observe", "--correct-mm", "--max-corrections", "--max-replans",
                                        "--place-adjustments", "--replan-planner", "--replan-time-limit"};
}

void addClosedLoopOptions(CLI::App& app, ClosedLoopArgs& a) {
  const char* group = "Closed loop (docs/formats.md, \"Closed-loop execution\")";
  flag(app, "--closed-loop", a.enabled, "look after every place, pick where objects are seen, correct and re-plan")
      ->group(group);
  option(app, "--observe", a.observe, "pixels|physics", "what the robot sees: an ID render with the arm, or the true poses")
      ->check(oneOf({"pixels", "physics"}))
      ->group(group);
  option(app, "--correct-mm", a.correct_mm, "MM", "observed goal error that is corrected")
      ->check(positive())
      ->default_str("half the tolerance")
      ->group(group);
  option(app, "--max-corrections", a.def.max_corrections, "N", "re-grasps per object")->check(closedRange(0, 1000))->group(group);
  option(app, "--max-replans", a.def.max_replans, "N", "re-plans per episode")->check(closedRange(0, 1000))->group(group);
  option(app, "--place-adjustments", a.def.place_adjustments, "N", "looks at the held object before each release")
      ->check(closedRange(0, 1000))
      ->group(group);
  option(app, "--replan-planner", a.def.replan_planner, "NAME", "the planner of re-plans")->group(group);
  option(app, "--replan-time-limit", a.def.replan_time_limit_s, "SEC", "the most a re-plan may take")
      ->check(closedRange(0.001, 3600, "s"))
      ->group(group);
  option(app, "--faults", a.faults, "FILE", "provoke the faults of this JSON file (pushes, drops), whatever the loop")
      ->group(group);
}

std::vector<sim::Fault> faults(const ClosedLoopArgs& a) { return a.faults ? sim::readFaultsFile(*a.faults) : std::vector<sim::Fault>{}; }

std::optional<sim::ClosedLoopDef> closedLoop(const ClosedLoopArgs& a, const CLI::App& app) {
  if (!a.enabled) {
    for (const char* f : kClosedLoopFlags)
      if (app.count(f) > 0) throw UsageError(std::string(f) + ": needs --closed-loop");
    return std::nullopt;
  }
  sim::ClosedLoopDef d = a.def;
  d.observe = a.observe == "pixels" ? sim::ObserveMode::kPixels : sim::ObserveMode::kPhysics;
  if (a.correct_mm) d.correct_mm = *a.correct_mm;
  return d;
}

}  // namespace rearrange::cli
