// rearrange.generate / planners / plan / validate / optimize_stands / simulate / rollout / render:
// the tabletop family.
#include <chrono>
#include <cstring>
#include <optional>
#include <string>
#include <utility>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "convert.h"
#include "families.h"
#include "keywords.h"
#include "module.h"
#include "picture.h"
#include "rearrange/render/pixel_observer.h"
#include "rearrange/render/simulation_report.h"
#include "rearrange/sim/rollout.h"
#include "rearrange/render/tabletop_view.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/stands.h"

namespace rearrange::python {
namespace tt = rearrange::tabletop;
namespace {

py::object generate(std::int64_t objects, double density, const std::string& robot,
                    const py::object& seed_arg, std::pair<double, double> table,
                    double manipulation_cost, double separation,
                    std::optional<std::pair<double, double>> robot_start,
                    std::optional<std::string> name, double time_limit) {
  tt::GeneratorDef def;
  def.objects = static_cast<int>(std::clamp<std::int64_t>(objects, -1, 1 << 30));
  def.density = density;
  def.table = tt::Table{table.first, table.second};
  def.robot = tt::parseRobotType(robot, "robot");
  if (robot_start) def.robot_start = tt::Vec2(robot_start->first, robot_start->second);
  def.manipulation_cost = manipulation_cost;
  def.separation = separation;
  const std::uint64_t seed = seedArgument(seed_arg);
  // as `rearrange generate` names it, the density as Python writes it
  def.name = name ? *name
                  : "generated n=" + std::to_string(def.objects) +
                        " D=" + std::string(py::repr(py::float_(density))) +
                        " seed=" + std::to_string(seed);
  positiveArgument(time_limit, "time_limit");
  std::atomic<bool> stop{false};
  def.termination = Termination::timeLimit(time_limit).withStopFlag(&stop);
  std::optional<tt::Instance> inst;
  Interruptible run;
  run.run(
      [&] {
        Rng rng(seed);
        inst = tt::generateInstanceWithin(def, rng);
      },
      stop);
  run.finish(false);
  if (!inst)
    throw TimedOut("generate: no instance within the time limit of " + Json(time_limit).dump() +
                   " s (time_limit)");
  return toPython(tt::instanceToJson(*inst));
}

// The episode keywords of simulate and rollout: world_scale, disk_height, robot_dynamics, perturb
// (a dict of a perturbation file) with seed, faults (the list of a faults file), closed_loop with
// observe, correct_mm, max_corrections, max_replans, place_adjustments, replan_planner,
// replan_time_limit.
sim::SimConfig episodeConfig(Keywords& kw, double tolerance_mm, bool closed_loop) {
  sim::SimConfig cfg;
  cfg.tolerance_mm = tolerance_mm;
  // given, world_scale wins over the scale an instance's reach implies (stand_reach / reach)
  if (kw.has("world_scale")) cfg.scale_to_reach = false;
  cfg.world_scale = kw.number("world_scale").value_or(cfg.world_scale);
  cfg.disk_height = kw.number("disk_height").value_or(cfg.disk_height);
  robotDynamicsKeyword(kw, cfg.world);
  if (const auto p = kw.json("perturb"))
    cfg.perturbation = sim::perturbationFromJson(*p, "perturb", sim::PerturbationFamily::kTabletop);
  if (const auto seed = kw.integer("seed")) cfg.perturbation_seed = static_cast<std::uint64_t>(*seed);
  if (const auto f = kw.jsonList("faults")) cfg.faults = sim::faultsFromJson(*f, "faults");
  const char* loop_keywords[] = {"observe", "correct_mm", "max_corrections", "max_replans", "place_adjustments",
                                 "replan_planner", "replan_time_limit"};
  if (!closed_loop) {
    for (const char* k : loop_keywords)
      if (kw.has(k)) throw InputError(std::string(k) + ": needs closed_loop=True");
    return cfg;
  }
  sim::ClosedLoopDef d;
  const std::string observe = kw.text("observe").value_or("pixels");
  if (observe != "pixels" && observe != "physics")
    throw InputError("observe: must be pixels or physics, got '" + observe + "'");
  d.observe = observe == "pixels" ? sim::ObserveMode::kPixels : sim::ObserveMode::kPhysics;
  d.correct_mm = kw.number("correct_mm").value_or(d.correct_mm);
  d.max_corrections = static_cast<int>(kw.integer("max_corrections").value_or(d.max_corrections));
  d.max_replans = static_cast<int>(kw.integer("max_replans").value_or(d.max_replans));
  d.place_adjustments = static_cast<int>(kw.integer("place_adjustments").value_or(d.place_adjustments));
  d.replan_planner = kw.text("replan_planner").value_or(d.replan_planner);
  d.replan_time_limit_s = kw.number("replan_time_limit").value_or(d.replan_time_limit_s);
  cfg.closed_loop = d;
  return cfg;
}

py::object rollout(const py::dict& instance, const py::dict& plan, int episodes, py::handle seed, int jobs,
                   double tolerance_mm, bool closed_loop, const py::kwargs& kwargs) {
  Keywords kw(kwargs, "rollout");
  sim::SimConfig cfg = episodeConfig(kw, tolerance_mm, closed_loop);
  kw.finish();
  render::checkSimConfig(cfg);
  sim::RolloutDef def;
  def.episodes = episodes;
  def.jobs = jobs;
  def.seed = seedArgument(seed);
  if (episodes < 1) throw InputError("episodes: must be a positive integer, got " + std::to_string(episodes));
  if (jobs < 1) throw InputError("jobs: must be a positive integer, got " + std::to_string(jobs));
  const tt::Instance inst = instanceArgument<TabletopIo>(instance);
  const tt::Plan p = planArgument<TabletopIo>(plan);
  render::usePixelEyes(cfg, inst);
  Json out;
  {
    const py::gil_scoped_release release;
    const auto start = std::chrono::steady_clock::now();
    const std::vector<Json> reports = sim::rolloutTabletop(inst, p, cfg, def);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out = Json{{"summary", sim::rolloutSummary(reports, "tabletop", "max_goal_error_mm", wall)}, {"episodes", reports}};
  }
  return toPython(out);
}

py::object simulate(const py::dict& instance, const py::dict& plan, double tolerance_mm,
                    const std::optional<std::string>& render_dir, bool closed_loop, const py::kwargs& kwargs) {
  Keywords kw(kwargs, "simulate");
  const sim::SimConfig cfg = episodeConfig(kw, tolerance_mm, closed_loop);
  const std::optional<render::EvidenceDef> evidence = evidenceArgument(kw, render_dir, {});
  const render::GlBackend gl = glArgument(kw);
  kw.finish();
  const tt::Instance inst = instanceArgument<TabletopIo>(instance);
  const tt::Plan p = planArgument<TabletopIo>(plan);
  Json report;
  {
    const py::gil_scoped_release release;
    report = render::simulateTabletop(inst, p, cfg, evidence, gl).json;
  }
  return toPython(report);
}

py::array render(const py::dict& instance, const std::optional<py::dict>& plan,
                 const std::string& view, std::int64_t width, std::int64_t height,
                 const py::kwargs& kwargs) {
  Keywords kw(kwargs, "render");
  const render::OrbitView camera = orbitArgument(kw, {});
  const render::GlBackend gl = glArgument(kw);
  kw.finish();
  checkPictureArguments(view, width, height);
  if (view == "perspective") render::checkOrbitView(camera);
  const tt::Instance inst = instanceArgument<TabletopIo>(instance);
  std::optional<tt::Plan> p;
  if (plan) {
    p = planArgument<TabletopIo>(*plan);
    const tt::ValidationResult v = tt::validatePlan(inst, p->actions);
    if (!v.valid &&
        PyErr_WarnEx(PyExc_UserWarning, ("the plan is invalid: " + v.reason).c_str(), 1) != 0)
      throw py::error_already_set();
  }
  render::Image img;
  {
    const py::gil_scoped_release release;
    const render::TabletopFrame frame = render::sceneFrame(inst, p ? &p->actions : nullptr);
    render::TabletopRenderer renderer(render::createOffscreenContext(gl));
    const int w = static_cast<int>(width), h = static_cast<int>(height);
    img = view == "top" ? renderer.topDownFitted(frame, w, h)
                        : renderer.perspective(frame, w, h, 2, camera);
  }
  return imageArray(img);
}

// The plan with the stands that minimise a mobile base's travel (as `rearrange stands`).
py::object optimizeStands(const py::dict& instance, const py::dict& plan) {
  const tt::Instance inst = instanceArgument<TabletopIo>(instance);
  if (inst.robot().type != tt::RobotType::kMobile)
    throw InputError("instance: robot.type: stands are where a mobile base stops; the robot is stationary");
  tt::Plan p = planArgument<TabletopIo>(plan);
  const tt::StandsResult r = tt::optimizeStands(inst, p.actions);
  if (!r.feasible) throw InputError("plan: " + r.reason);
  p.actions = r.actions;
  p.cost = r.cost;
  return toPython(tt::planToJson(p));
}

}  // namespace

void defineTabletop(py::module_& m) {
  m.def("generate", &generate, py::arg("objects"), py::arg("density"),
        py::arg("robot") = "stationary", py::arg("seed") = 0, py::kw_only(),
        py::arg("table") = std::pair{1.0, 1.0}, py::arg("manipulation_cost") = 0.001,
        py::arg("separation") = 1.04, py::arg("robot_start") = py::none(),
        py::arg("name") = py::none(), py::arg("time_limit") = 60.0,
        "A random tabletop instance (as `rearrange generate`): objects equal disks at density D on "
        "a\n"
        "table (W, H) metres, start and goal each a random valid arrangement. TimeoutError when "
        "none\n"
        "is found within time_limit seconds.");
  defineFamily<TabletopIo>(m, "trlb");
  m.def("optimize_stands", &optimizeStands, py::arg("instance"), py::arg("plan"),
        "The plan with pick_stand and place_stand on every action: the boundary points within\n"
        "robot.reach that minimise the mobile base's travel (as `rearrange stands`; without reach\n"
        "one stand, the base's start, serves everything). The cost never rises. ValueError for a\n"
        "stationary robot or a location beyond reach of the whole boundary.");
  m.def(
      "simulate", &simulate, py::arg("instance"), py::arg("plan"), py::arg("tolerance_mm") = 5.0,
      py::arg("render_dir") = py::none(), py::arg("closed_loop") = false,
      "Executes the plan in Bullet and returns the report of `rearrange simulate`. Options:\n"
      "world_scale (default 0.4; an instance with robot.reach: 0.30 / reach, docs/formats.md), "
      "disk_height;\n"
      "robot_dynamics ('multibody', the default, or 'kinematic': faster, docs/formats.md);\n"
      "perturb (a perturbation file's dict) and seed; faults (a faults file's\n"
      "list: pushes and drops, docs/formats.md); closed_loop=True with\n"
      "observe ('pixels' or 'physics'), correct_mm, max_corrections, max_replans, "
      "place_adjustments,\n"
      "replan_planner, replan_time_limit; with render_dir the evidence (and report.image_check, "
      "evidence):\n"
      "width, height, fps, speedup (of animation.gif; default: at most 20 s), id_resolution, view\n"
      "('perspective' or 'top'), azimuth, elevation,\n"
      "distance, fov; gl ('egl', 'osmesa' or 'auto': EGL when it starts, else OSMesa) for the "
      "evidence\n"
      "and the pixel observer; report.gl says which drew the evidence.");
  m.def("rollout", &rollout, py::arg("instance"), py::arg("plan"), py::arg("episodes") = 10, py::arg("seed") = 1,
        py::arg("jobs") = 1, py::arg("tolerance_mm") = 5.0, py::arg("closed_loop") = false,
        "Executes the plan in `episodes` perturbed episodes (as `rearrange rollout`, the plan given),\n"
        "episode k with perturbation seed deriveSeed(seed, k), each in its own process, `jobs` at a\n"
        "time; returns {'summary': the rollout summary, 'episodes': every episode's report}. Takes\n"
        "simulate's keywords (perturb, closed_loop's options) but render_dir.");
  m.def(
      "render", &render, py::arg("instance"), py::arg("plan") = py::none(), py::arg("view") = "top",
      py::arg("width") = 640, py::arg("height") = 480,
      "The start arrangement with goal outlines (and the plan's diagram) as a (height, width, 3)\n"
      "uint8 array; view 'top' (the table fitted in) or 'perspective' (camera: azimuth, "
      "elevation,\n"
      "distance, fov); gl: 'egl', 'osmesa' or 'auto' (EGL when it starts, else OSMesa).");
}

}  // namespace rearrange::python
