#include "rearrange/tabletop/io.h"

#include <cmath>

#include "rearrange/common/file_io.h"

namespace rearrange::tabletop {
namespace {

Vec2 readPoint(const Json& j, const std::string& path) {
  requireArray(j, path, 2);
  return Vec2(readFiniteNumber(j[0], path + "[0]"), readFiniteNumber(j[1], path + "[1]"));
}

Json pointJson(const Vec2& p) { return Json::array({p.x(), p.y()}); }

int readId(const Json& j, const std::string& path) {
  const std::int64_t id = readInteger(j, path);
  if (id < 0) throwFieldValue(path, "must be non-negative", j);
  if (id > INT32_MAX) throwFieldValue(path, "is too large", j);
  return static_cast<int>(id);
}

void requireType(JsonObjectReader& r, const char* expected) {
  const Json& t = r.required("type");
  const std::string got = readString(t, r.fieldPath("type"));
  if (got != expected) throwFieldValue(r.fieldPath("type"), std::string("must be \"") + expected + "\"", t);
}

PlanCost readCost(const Json& j, const std::string& path) {
  JsonObjectReader r(j, path);
  PlanCost c;
  c.travel = readFiniteNumber(r.required("travel"), r.fieldPath("travel"));
  c.manipulation = readFiniteNumber(r.required("manipulation"), r.fieldPath("manipulation"));
  c.total = readFiniteNumber(r.required("total"), r.fieldPath("total"));
  r.finish();
  return c;
}

}  // namespace

Instance instanceFromJson(const Json& j) {
  JsonObjectReader r(j, "");
  requireType(r, "tabletop");
  InstanceDef def;
  if (const Json* v = r.optional("name")) def.name = readString(*v, "name");

  {
    JsonObjectReader t(r.required("table"), "table");
    const Vec2 size = readPoint(t.required("size"), "table.size");
    def.table.width = size.x();
    def.table.height = size.y();
    t.finish();
  }
  {
    JsonObjectReader rb(r.required("robot"), "robot");
    def.robot.type = parseRobotType(readString(rb.required("type"), "robot.type"), "robot.type");
    def.robot.start = readPoint(rb.required("start"), "robot.start");
    if (const Json* v = rb.optional("reach")) def.robot.reach = readFiniteNumber(*v, "robot.reach");
    rb.finish();
  }
  def.manipulation_cost = readFiniteNumber(r.required("manipulation_cost"), "manipulation_cost");

  const Json& objects = requireArray(r.required("objects"), "objects");
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string p = "objects[" + std::to_string(i) + "]";
    JsonObjectReader o(objects[i], p);
    Disk d;
    d.id = readId(o.required("id"), o.fieldPath("id"));
    d.radius = readFiniteNumber(o.required("radius"), o.fieldPath("radius"));
    d.start = readPoint(o.required("start"), o.fieldPath("start"));
    d.goal = readPoint(o.required("goal"), o.fieldPath("goal"));
    o.finish();
    def.disks.push_back(d);
  }
  r.finish();
  return Instance::create(std::move(def));
}

Json instanceToJson(const Instance& inst) {
  Json j;
  j["type"] = "tabletop";
  if (!inst.name().empty()) j["name"] = inst.name();
  j["table"] = {{"size", {inst.table().width, inst.table().height}}};
  j["robot"] = {{"type", robotTypeName(inst.robot().type)}, {"start", pointJson(inst.robot().start)}};
  if (inst.robot().reach) j["robot"]["reach"] = *inst.robot().reach;
  j["manipulation_cost"] = inst.manipulationCost();
  Json objects = Json::array();
  for (const Disk& d : inst.disks())
    objects.push_back({{"id", d.id}, {"radius", d.radius}, {"start", pointJson(d.start)}, {"goal", pointJson(d.goal)}});
  j["objects"] = std::move(objects);
  return j;
}

Instance readInstanceFile(const std::string& path) {
  const Json j = readJsonFile(path);
  try {
    return instanceFromJson(j);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

Plan planFromJson(const Json& j) {
  JsonObjectReader r(j, "");
  requireType(r, "tabletop-plan");
  Plan plan;
  if (const Json* v = r.optional("planner")) plan.planner = readString(*v, "planner");
  if (const Json* v = r.optional("status")) plan.status = parseSolveStatus(readString(*v, "status"), "status");
  const Json& actions = requireArray(r.required("actions"), "actions");
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const std::string p = "actions[" + std::to_string(i) + "]";
    JsonObjectReader a(actions[i], p);
    Action act;
    act.object = readId(a.required("object"), a.fieldPath("object"));
    act.pick = readPoint(a.required("pick"), a.fieldPath("pick"));
    act.place = readPoint(a.required("place"), a.fieldPath("place"));
    if (const Json* v = a.optional("pick_stand")) act.pick_stand = readPoint(*v, a.fieldPath("pick_stand"));
    if (const Json* v = a.optional("place_stand")) act.place_stand = readPoint(*v, a.fieldPath("place_stand"));
    a.finish();
    plan.actions.push_back(act);
  }
  if (const Json* v = r.optional("cost")) plan.cost = readCost(*v, "cost");
  if (const Json* v = r.optional("stats")) plan.stats = planStatsFromJson(*v, "stats");
  r.finish();
  return plan;
}

Json costToJson(const PlanCost& c) {
  return Json{{"travel", c.travel}, {"manipulation", c.manipulation}, {"total", c.total}};
}

Json validationToJson(const ValidationResult& v) {
  Json out{{"valid", v.valid}, {"reason", v.reason}, {"actions", v.actions}};
  if (v.valid) {
    out["cost"] = costToJson(v.cost);
  } else {
    out["cost"] = nullptr;
    out["violation"] = violationName(v.violation);
    out["action_index"] = v.action_index;
  }
  return out;
}

Json planToJson(const Plan& plan) {
  Json j;
  j["type"] = "tabletop-plan";
  j["planner"] = plan.planner;
  j["status"] = solveStatusName(plan.status);
  Json actions = Json::array();
  for (const Action& a : plan.actions) {
    Json action{{"object", a.object}, {"pick", pointJson(a.pick)}, {"place", pointJson(a.place)}};
    if (a.pick_stand) action["pick_stand"] = pointJson(*a.pick_stand);
    if (a.place_stand) action["place_stand"] = pointJson(*a.place_stand);
    actions.push_back(std::move(action));
  }
  j["actions"] = std::move(actions);
  j["cost"] = costToJson(plan.cost);
  j["stats"] = planStatsToJson(plan.stats);
  return j;
}

Plan readPlanFile(const std::string& path) {
  const Json j = readJsonFile(path);
  try {
    return planFromJson(j);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

std::string toText(const Json& j) { return j.dump(2) + "\n"; }

}  // namespace rearrange::tabletop
