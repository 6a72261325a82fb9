// rearrange.lattice.generate / planners / plan / validate / simulate / render.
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
#include "rearrange/lattice/generator.h"
#include "rearrange/render/lattice_view.h"
#include "rearrange/render/simulation_report.h"

namespace rearrange::python {
namespace lat = rearrange::lattice;
namespace {

py::object generate(std::pair<std::int64_t, std::int64_t> shape, std::int64_t buffers,
                    double pick_swap_cost, double travel_cost, const py::object& seed_arg) {
  // beyond int: refused by the instance's limits, never wrapped round
  const auto clamped = [](std::int64_t x) {
    return static_cast<int>(std::clamp<std::int64_t>(x, -1, 1 << 30));
  };
  lat::GeneratorDef def;
  def.rows = clamped(shape.first);
  def.cols = clamped(shape.second);
  def.buffers = clamped(buffers);
  def.pick_swap_cost = pick_swap_cost;
  def.travel_cost = travel_cost;
  Rng rng(seedArgument(seed_arg));
  return toPython(lat::instanceToJson(lat::generateInstance(def, rng)));
}

py::object simulate(const py::dict& instance, const py::dict& plan, double tolerance_mm,
                    const std::optional<std::string>& render_dir, const py::kwargs& kwargs) {
  Keywords kw(kwargs, "lattice.simulate");
  sim::LatticeSimConfig cfg;
  cfg.tolerance_mm = tolerance_mm;
  cfg.cell_size = kw.number("cell_size").value_or(0.0);
  if (kw.has("cell_size") && !(cfg.cell_size > 0))
    throw InputError("cell_size: must be in (0, 0.2] m, got " + Json(cfg.cell_size).dump());
  cfg.time_limit_s = positiveArgument(kw.number("time_limit").value_or(600.0), "time_limit");
  robotDynamicsKeyword(kw, cfg.world);
  const std::optional<render::EvidenceDef> evidence =
      evidenceArgument(kw, render_dir, render::latticeEvidenceDefaults());
  kw.finish();
  const lat::Instance inst = instanceArgument<LatticeIo>(instance);
  const lat::Plan p = planArgument<LatticeIo>(plan);
  render::LatticeSimulation simulation;
  {
    const py::gil_scoped_release release;
    simulation = render::simulateLattice(inst, p, cfg, evidence);
  }
  if (simulation.report.timed_out)
    throw TimedOut("lattice.simulate: stopped after " +
                   std::to_string(simulation.report.operations.size()) + " of " +
                   std::to_string(p.operations.size()) + " operations: the time limit of " +
                   Json(cfg.time_limit_s).dump() + " s (time_limit) ran out");
  return toPython(simulation.json);
}

py::array render(const py::dict& instance, const std::optional<py::dict>& plan,
                 const std::string& view, std::int64_t width, std::int64_t height, bool plain,
                 const py::kwargs& kwargs) {
  Keywords kw(kwargs, "lattice.render");
  render::LatticePictureDef def;
  def.camera = orbitArgument(kw, def.camera);
  def.gl = glArgument(kw);
  kw.finish();
  checkPictureArguments(view, width, height);
  if (view == "perspective") render::checkOrbitView(def.camera);
  def.top = view == "top";
  def.fitted = true;
  def.width = static_cast<int>(width);
  def.height = static_cast<int>(height);
  def.plain = plain;
  const lat::Instance inst = instanceArgument<LatticeIo>(instance);
  std::optional<lat::Plan> p;
  if (plan) p = planArgument<LatticeIo>(*plan);
  def.title = inst.name();
  render::LatticePicture picture;
  {
    const py::gil_scoped_release release;
    picture = render::renderLattice(inst, p ? &*p : nullptr, def);
  }
  if (!picture.plan_valid &&
      PyErr_WarnEx(PyExc_UserWarning, ("the plan is invalid: " + picture.plan_reason).c_str(), 1) != 0)
    throw py::error_already_set();
  return imageArray(picture.image);
}

}  // namespace

void defineLattice(py::module_& m) {
  m.def("generate", &generate, py::arg("shape"), py::arg("buffers") = 1,
        py::arg("pick_swap_cost") = 1.0, py::arg("travel_cost") = 1.0, py::arg("seed") = 0,
        "A random lattice instance (as `rearrange lattice generate`): shape (rows, cols), a random "
        "start\n"
        "permutation, goal ordered.");
  defineFamily<LatticeIo>(m, "dp");
  m.def("simulate", &simulate, py::arg("instance"), py::arg("plan"), py::arg("tolerance_mm") = 5.0,
        py::arg("render_dir") = py::none(),
        "Executes the plan in Bullet with the k-buffer cup tool and returns the report of "
        "`rearrange\n"
        "lattice simulate`. Options: cell_size (m), robot_dynamics ('multibody' or 'kinematic'),\n"
        "time_limit (s of wall clock, default 600;\n"
        "TimeoutError when it runs out); with render_dir the evidence options of "
        "rearrange.simulate.");
  m.def("render", &render, py::arg("instance"), py::arg("plan") = py::none(),
        py::arg("view") = "top", py::arg("width") = 640, py::arg("height") = 480,
        py::arg("plain") = true,
        "The tray with every object in its start cell and each cell's goal object as a ring (and\n"
        "the plan's diagram) as a (height, width, 3) uint8 array, as `rearrange lattice render`;\n"
        "view 'top' (the tray fitted in) or 'perspective' (camera: azimuth, elevation, distance,\n"
        "fov); plain=False adds the title, legend and numbers (the image then grows by them); gl:\n"
        "'egl', 'osmesa' or 'auto' (EGL when it starts, else OSMesa).");
}

}  // namespace rearrange::python
