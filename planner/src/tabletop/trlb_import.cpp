#include "rearrange/tabletop/trlb_import.h"

#include <cmath>

#include "rearrange/common/json_reader.h"

namespace rearrange::tabletop {
namespace {

struct TrlbFile {
  double radius, width, height;
  std::vector<Vec2> points;
};

TrlbFile readTrlbFile(const Json& j, const std::string& path) {
  try {
    JsonObjectReader r(j, "");
    TrlbFile f;
    f.radius = readFiniteNumber(r.required("Object_Radius"), "Object_Radius");
    if (f.radius <= 0) throwFieldValue("Object_Radius", "must be positive", j["Object_Radius"]);
    const std::string shape = readString(r.required("Object_Shape"), "Object_Shape");
    if (shape != "disc") throwFieldValue("Object_Shape", "must be \"disc\"", j["Object_Shape"]);
    readFiniteNumber(r.required("Workspace_Density"), "Workspace_Density");
    f.width = readFiniteNumber(r.required("Workspace_Width"), "Workspace_Width");
    f.height = readFiniteNumber(r.required("Workspace_Height"), "Workspace_Height");
    const std::int64_t n = readInteger(r.required("number_of_objects"), "number_of_objects");
    const Json& pts = requireArray(r.required("point_list"), "point_list");
    if (n < 0 || static_cast<std::size_t>(n) != pts.size())
      throwFieldValue("number_of_objects", "must equal the length of point_list (" +
                                               std::to_string(pts.size()) + ")",
                      j["number_of_objects"]);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const std::string p = "point_list[" + std::to_string(i) + "]";
      requireArray(pts[i], p, 2);
      f.points.emplace_back(readFiniteNumber(pts[i][0], p + "[0]"), readFiniteNumber(pts[i][1], p + "[1]"));
    }
    r.finish();
    return f;
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

void checkScale(const TrlbImportDef& def) {
  if (!(std::isfinite(def.units_per_metre) && def.units_per_metre > 0))
    throw InputError("--scale: must be a positive number");
}

}  // namespace

Instance importTrlbPair(const std::string& start_path, const std::string& goal_path,
                        const TrlbImportDef& def) {
  checkScale(def);
  const Json start = readJsonFile(start_path);
  const Json goal = readJsonFile(goal_path);
  return importTrlbJson(start, goal, def, start_path, goal_path);
}

Instance importTrlbJson(const Json& start, const Json& goal, const TrlbImportDef& def,
                        const std::string& start_path, const std::string& goal_path) {
  checkScale(def);
  const TrlbFile s = readTrlbFile(start, start_path);
  const TrlbFile g = readTrlbFile(goal, goal_path);
  if (s.points.size() != g.points.size())
    throw InputError(goal_path + ": point_list has " + std::to_string(g.points.size()) +
                     " objects, the start file " + std::to_string(s.points.size()));
  if (s.radius != g.radius || s.width != g.width || s.height != g.height)
    throw InputError(goal_path + ": radius or workspace size differs from " + start_path);
  const double k = 1.0 / def.units_per_metre;
  InstanceDef inst;
  inst.table = Table{s.width * k, s.height * k};
  inst.robot.type = def.robot;
  inst.robot.start = Vec2(inst.table.width / 2, 0.0);
  inst.manipulation_cost = def.manipulation_cost_units * k;
  for (std::size_t i = 0; i < s.points.size(); ++i)
    inst.disks.push_back(Disk{static_cast<int>(i), s.radius * k, s.points[i] * k, g.points[i] * k});
  try {
    return Instance::create(std::move(inst));
  } catch (const InputError& e) {
    throw InputError(start_path + " + " + goal_path + ": " + e.what());
  }
}

}  // namespace rearrange::tabletop
