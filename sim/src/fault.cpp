#include "rearrange/sim/fault.h"

#include <limits>

namespace rearrange::sim {
namespace {

constexpr std::int64_t kMaxAction = 1000000;

int readAction(JsonObjectReader& r) {
  const std::string path = r.fieldPath("action");
  const std::int64_t a = readInteger(r.required("action"), path);
  if (a < -1 || a > kMaxAction) throwFieldValue(path, "must be -1 (before the first look) or an action index", a);
  return static_cast<int>(a);
}

}  // namespace

std::vector<Fault> faultsFromJson(const Json& j, const std::string& path) {
  requireArray(j, path);
  std::vector<Fault> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string at = path + "[" + std::to_string(i) + "]";
    if (!j[i].is_object()) throwFieldValue(at, "must be an object with kind push or drop", j[i]);
    JsonObjectReader r(j[i], at);
    Fault f;
    const std::string kind = readString(r.required("kind"), r.fieldPath("kind"));
    if (kind == "push") {
      f.kind = Fault::kPush;
      f.action = readAction(r);
      const std::int64_t id = readInteger(r.required("object"), r.fieldPath("object"));
      if (id < 0 || id > std::numeric_limits<int>::max()) throwFieldValue(r.fieldPath("object"), "must be an object id", id);
      f.object = static_cast<int>(id);
      const std::string o = r.fieldPath("offset_mm");
      const Json& v = requireArray(r.required("offset_mm"), o, 2);
      f.offset_mm = Eigen::Vector2d(readFiniteNumber(v[0], o + "[0]"), readFiniteNumber(v[1], o + "[1]"));
    } else if (kind == "drop") {
      f.kind = Fault::kDrop;
      f.action = readAction(r);
      if (f.action < 0) throwFieldValue(r.fieldPath("action"), "must be an action index (a drop needs an action)", f.action);
    } else {
      throwFieldValue(r.fieldPath("kind"), "must be push or drop", kind);
    }
    r.finish();
    out.push_back(f);
  }
  return out;
}

std::vector<Fault> readFaultsFile(const std::string& path) { return faultsFromJson(readJsonFile(path), path); }

Json faultsToJson(const std::vector<Fault>& faults) {
  Json out = Json::array();
  for (const Fault& f : faults) {
    if (f.kind == Fault::kPush)
      out.push_back({{"kind", "push"}, {"action", f.action}, {"object", f.object}, {"offset_mm", {f.offset_mm.x(), f.offset_mm.y()}}});
    else
      out.push_back({{"kind", "drop"}, {"action", f.action}});
  }
  return out;
}

}  // namespace rearrange::sim
