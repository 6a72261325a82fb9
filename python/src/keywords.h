#pragma once
// Keyword options of simulate() (the command's flags, spelled as keywords: docs/python.md), read
// one by one and checked for type; what is left over is an unexpected keyword (TypeError).
#include <cstdint>
#include <optional>
#include <set>
#include <string>

#include <pybind11/pybind11.h>

#include "rearrange/render/evidence.h"
#include "rearrange/sim/world.h"

namespace rearrange::python {
namespace py = pybind11;

class Keywords {
 public:
  Keywords(const py::kwargs& kwargs, std::string function)
      : kwargs_(kwargs), function_(std::move(function)) {}

  std::optional<double> number(const char* name);  // int or float
  std::optional<std::int64_t> integer(const char* name);
  std::optional<std::string> text(const char* name);
  std::optional<bool> boolean(const char* name);
  std::optional<Json> json(const char* name);      // any JSON value (a dict)
  std::optional<Json> jsonList(const char* name);  // a list of JSON values
  bool has(const char* name) const { return kwargs_.contains(name) && !kwargs_[name].is_none(); }
  // TypeError naming the first keyword nobody asked for.
  void finish() const;

 private:
  py::handle get(const char* name);
  template <typename T>
  std::optional<Json> typedJson(const char* name, const char* type);
  py::kwargs kwargs_;
  std::string function_;
  std::set<std::string> seen_;
};

// The evidence definition of simulate(render_dir=DIR, width, height, fps, id_resolution, view,
// azimuth, elevation, distance, fov) over `defaults`; empty without render_dir (then any of the
// others is a ValueError). Values are checked by the simulation (render/simulation_report.h).
std::optional<render::EvidenceDef> evidenceArgument(Keywords& keywords,
                                                    const std::optional<std::string>& render_dir,
                                                    const render::EvidenceDef& defaults);
// gl='egl'|'osmesa'|'auto' (default auto: EGL when it starts, else OSMesa), the GL back end of
// whatever the call renders (render/gl_context.h); anything else is a ValueError naming gl.
render::GlBackend glArgument(Keywords& keywords);
// robot_dynamics='multibody'|'kinematic' (sim/world.h) into world; anything else is a ValueError
// naming robot_dynamics.
void robotDynamicsKeyword(Keywords& keywords, sim::WorldDef& world);
// The camera keywords alone, over `defaults`.
render::OrbitView orbitArgument(Keywords& keywords, render::OrbitView defaults);

}  // namespace rearrange::python
