#include "keywords.h"

#include "convert.h"

#include <algorithm>

#include "rearrange/common/input_error.h"

namespace rearrange::python {
namespace {

std::string typeName(py::handle v) { return py::str(py::type::handle_of(v).attr("__name__")); }

}  // namespace

py::handle Keywords::get(const char* name) {
  seen_.insert(name);
  if (!kwargs_.contains(name)) return py::handle();
  const py::handle v = kwargs_[name];
  return v.is_none() ? py::handle() : v;
}

std::optional<double> Keywords::number(const char* name) {
  const py::handle v = get(name);
  if (!v) return std::nullopt;
  if (PyBool_Check(v.ptr()) ||
      !(PyFloat_Check(v.ptr()) || PyLong_Check(v.ptr()) || PyIndex_Check(v.ptr())))
    throw py::type_error(function_ + "(): " + name + " must be a number, got " + typeName(v));
  return py::cast<double>(v);
}

std::optional<std::int64_t> Keywords::integer(const char* name) {
  const py::handle v = get(name);
  if (!v) return std::nullopt;
  if (PyBool_Check(v.ptr()) || !PyIndex_Check(v.ptr()))
    throw py::type_error(function_ + "(): " + name + " must be an int, got " + typeName(v));
  int overflow = 0;
  const py::object i = py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr()));
  const long long x = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
  if (overflow)
    throw InputError(std::string(name) + ": is out of range, got " + std::string(py::str(v)));
  return x;
}

std::optional<std::string> Keywords::text(const char* name) {
  const py::handle v = get(name);
  if (!v) return std::nullopt;
  if (!py::isinstance<py::str>(v))
    throw py::type_error(function_ + "(): " + name + " must be a str, got " + typeName(v));
  return std::string(py::str(v));
}

std::optional<bool> Keywords::boolean(const char* name) {
  const py::handle v = get(name);
  if (!v) return std::nullopt;
  if (!PyBool_Check(v.ptr()))
    throw py::type_error(function_ + "(): " + name + " must be a bool, got " + typeName(v));
  return v.ptr() == Py_True;
}

std::optional<Json> Keywords::json(const char* name) { return typedJson<py::dict>(name, "dict"); }

std::optional<Json> Keywords::jsonList(const char* name) { return typedJson<py::list>(name, "list"); }

template <typename T>
std::optional<Json> Keywords::typedJson(const char* name, const char* type) {
  const py::handle v = get(name);
  if (!v) return std::nullopt;
  if (!py::isinstance<T>(v)) throw py::type_error(function_ + "(): " + name + " must be a " + type + ", got " + typeName(v));
  return toJson(v);
}

void Keywords::finish() const {
  for (const auto& [k, v] : kwargs_) {
    const std::string name = py::str(k);
    if (!seen_.count(name))
      throw py::type_error(function_ + "() got an unexpected keyword argument '" + name + "'");
  }
}

render::OrbitView orbitArgument(Keywords& kw, render::OrbitView v) {
  v.azimuth_deg = kw.number("azimuth").value_or(v.azimuth_deg);
  v.elevation_deg = kw.number("elevation").value_or(v.elevation_deg);
  v.distance = kw.number("distance").value_or(v.distance);
  v.fov_y_deg = kw.number("fov").value_or(v.fov_y_deg);
  return v;
}

render::GlBackend glArgument(Keywords& kw) {
  const std::optional<std::string> gl = kw.text("gl");
  if (!gl) return render::GlBackend::kAuto;
  if (*gl == "egl") return render::GlBackend::kEgl;
  if (*gl == "osmesa") return render::GlBackend::kOsMesa;
  if (*gl == "auto") return render::GlBackend::kAuto;
  throw InputError("gl: must be egl, osmesa or auto, got '" + *gl + "'");
}

void robotDynamicsKeyword(Keywords& kw, sim::WorldDef& world) {
  const std::optional<std::string> name = kw.text("robot_dynamics");
  if (!name) return;
  try {
    world.robot_dynamics = sim::robotDynamicsFromName(*name, "robot_dynamics");
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
}

std::optional<render::EvidenceDef> evidenceArgument(Keywords& kw,
                                                    const std::optional<std::string>& render_dir,
                                                    const render::EvidenceDef& defaults) {
  render::EvidenceDef d = defaults;
  const auto width = kw.integer("width"), height = kw.integer("height");
  const auto fps = kw.number("fps"), id = kw.number("id_resolution"), speedup = kw.number("speedup");
  const auto view = kw.text("view");
  const auto replay = kw.boolean("replay");
  d.camera = orbitArgument(kw, d.camera);
  d.gl = glArgument(kw);
  if (!render_dir) {
    for (const char* name : {"width", "height", "fps", "speedup", "id_resolution", "view", "azimuth",
                             "elevation", "distance", "fov", "replay"})
      if (kw.has(name))
        throw InputError(std::string(name) + ": applies to rendered evidence; give render_dir too");
    return std::nullopt;
  }
  d.directory = *render_dir;
  if (view && *view != "top" && *view != "perspective")
    throw InputError("view: must be perspective or top, got '" + *view + "'");
  d.top_frames = view && *view == "top";
  // beyond int: refused by the size checks, never wrapped round
  const auto side = [](std::int64_t x) {
    return static_cast<int>(std::clamp<std::int64_t>(x, -1, 1 << 30));
  };
  d.width = width ? side(*width) : d.width;
  d.height = height ? side(*height) : d.height;
  d.fps = fps.value_or(d.fps);
  // 0 is the C++ default (fit into 20 s), not a value to pass
  if (speedup && !(*speedup > 0 && *speedup <= 1e6))
    throw InputError("speedup: must be in (0, 1e6] simulated seconds per second of the GIF, got " +
                     Json(*speedup).dump());
  d.speedup = speedup.value_or(d.speedup);
  d.id_px_per_mm = id.value_or(d.id_px_per_mm);
  d.replay = replay.value_or(d.replay);
  return d;
}

}  // namespace rearrange::python
