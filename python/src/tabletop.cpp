// rearrange.generate / planners / plan / validate / simulate / render: the tabletop family.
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
#include "rearrange/render/simulation_report.h"
#include "rearrange/render/tabletop_view.h"
#include "rearrange/tabletop/generator.h"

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

py::object simulate(const py::dict& instance, const py::dict& plan, double tolerance_mm,
                    const std::optional<std::string>& render_dir, const py::kwargs& kwargs) {
  Keywords kw(kwargs, "simulate");
  sim::SimConfig cfg;
  cfg.tolerance_mm = tolerance_mm;
  cfg.world_scale = kw.number("world_scale").value_or(cfg.world_scale);
  cfg.disk_height = kw.number("disk_height").value_or(cfg.disk_height);
  const std::optional<render::EvidenceDef> evidence = evidenceArgument(kw, render_dir, {});
  kw.finish();
  const tt::Instance inst = instanceArgument<TabletopIo>(instance);
  const tt::Plan p = planArgument<TabletopIo>(plan);
  Json report;
  {
    const py::gil_scoped_release release;
    report = render::simulateTabletop(inst, p, cfg, evidence).json;
  }
  return toPython(report);
}

py::array render(const py::dict& instance, const std::optional<py::dict>& plan,
                 const std::string& view, std::int64_t width, std::int64_t height,
                 const py::kwargs& kwargs) {
  Keywords kw(kwargs, "render");
  const render::OrbitView camera = orbitArgument(kw, {});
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
    render::TabletopRenderer renderer;
    const int w = static_cast<int>(width), h = static_cast<int>(height);
    img = view == "top" ? renderer.topDownFitted(frame, w, h)
                        : renderer.perspective(frame, w, h, 2, camera);
  }
  return imageArray(img);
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
  m.def(
      "simulate", &simulate, py::arg("instance"), py::arg("plan"), py::arg("tolerance_mm") = 5.0,
      py::arg("render_dir") = py::none(),
      "Executes the plan in Bullet and returns the report of `rearrange simulate`. Options:\n"
      "world_scale, disk_height; with render_dir the evidence (and report.image_check, evidence):\n"
      "width, height, fps, id_resolution, view ('perspective' or 'top'), azimuth, elevation,\n"
      "distance, fov.");
  m.def(
      "render", &render, py::arg("instance"), py::arg("plan") = py::none(), py::arg("view") = "top",
      py::arg("width") = 640, py::arg("height") = 480,
      "The start arrangement with goal outlines (and the plan's diagram) as a (height, width, 3)\n"
      "uint8 array; view 'top' (the table fitted in) or 'perspective' (camera: azimuth, "
      "elevation,\n"
      "distance, fov).");
}

}  // namespace rearrange::python
