#include "rearrange/lattice/io.h"

#include <climits>

#include "rearrange/common/file_io.h"

namespace rearrange::lattice {
namespace {

// An integer in [lo, hi], else an InputError naming the field and the value.
int readIntIn(const Json& j, const std::string& path, std::int64_t lo, std::int64_t hi,
              const char* problem) {
  const std::int64_t v = readInteger(j, path);
  if (v > hi) throwFieldValue(path, "is too large (at most " + std::to_string(hi) + ")", j);
  if (v < lo) throwFieldValue(path, problem, j);
  return static_cast<int>(v);
}

std::vector<int> readArrangement(const Json& j, const std::string& path) {
  requireArray(j, path);
  std::vector<int> out;
  out.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i)
    out.push_back(readIntIn(j[i], path + "[" + std::to_string(i) + "]", INT_MIN, INT_MAX, "is out of range"));
  return out;
}

void requireType(JsonObjectReader& r, const char* expected) {
  const Json& t = r.required("type");
  const std::string got = readString(t, r.fieldPath("type"));
  if (got != expected) throwFieldValue(r.fieldPath("type"), std::string("must be \"") + expected + "\"", t);
}

// Objects in plans: a positive integer or null.
int readObjectOrNull(JsonObjectReader& r, const char* key) {
  const Json* v = r.optional(key);
  if (!v) return kNoObject;
  return readIntIn(*v, r.fieldPath(key), 1, INT_MAX, "must be a positive integer or null");
}

PlanCost readCost(const Json& j, const std::string& path) {
  JsonObjectReader r(j, path);
  PlanCost c;
  const Json& nv = r.required("operations");
  const std::int64_t n = readInteger(nv, r.fieldPath("operations"));
  if (n < 0) throwFieldValue(r.fieldPath("operations"), "must be non-negative", nv);
  c.operations = n;
  c.distance = readFiniteNumber(r.required("distance"), r.fieldPath("distance"));
  c.total = readFiniteNumber(r.required("total"), r.fieldPath("total"));
  r.finish();
  return c;
}

template <typename T, typename F>
T withPath(const std::string& path, F&& f) {
  const Json j = readJsonFile(path);
  try {
    return f(j);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

}  // namespace

Instance instanceFromJson(const Json& j) {
  JsonObjectReader r(j, "");
  requireType(r, "lattice");
  InstanceDef def;
  if (const Json* v = r.optional("name")) def.name = readString(*v, "name");
  const Json& shape = requireArray(r.required("shape"), "shape", 2);
  def.rows = readIntIn(shape[0], "shape[0]", 1, INT_MAX, "must be a positive integer");
  def.cols = readIntIn(shape[1], "shape[1]", 1, INT_MAX, "must be a positive integer");
  def.buffers = readIntIn(r.required("buffers"), "buffers", 1, INT_MAX, "must be a positive integer");
  def.pick_swap_cost = readFiniteNumber(r.required("pick_swap_cost"), "pick_swap_cost");
  def.travel_cost = readFiniteNumber(r.required("travel_cost"), "travel_cost");
  // reject absurd shapes before reading arrays of that size
  if (static_cast<std::int64_t>(def.rows) * def.cols > kMaxCells)
    throwFieldValue("shape", "at most " + std::to_string(kMaxCells) + " cells", shape);
  def.start = readArrangement(r.required("start"), "start");
  def.goal = readArrangement(r.required("goal"), "goal");
  r.finish();
  return Instance::create(std::move(def));
}

Json instanceToJson(const Instance& inst) {
  Json j;
  j["type"] = "lattice";
  if (!inst.name().empty()) j["name"] = inst.name();
  j["shape"] = Json::array({inst.rows(), inst.cols()});
  j["buffers"] = inst.buffers();
  j["pick_swap_cost"] = inst.pickSwapCost();
  j["travel_cost"] = inst.travelCost();
  j["start"] = inst.start();
  j["goal"] = inst.goal();
  return j;
}

Instance readInstanceFile(const std::string& path) {
  return withPath<Instance>(path, [](const Json& j) { return instanceFromJson(j); });
}

Plan planFromJson(const Json& j) {
  JsonObjectReader r(j, "");
  requireType(r, "lattice-plan");
  Plan plan;
  if (const Json* v = r.optional("planner")) plan.planner = readString(*v, "planner");
  if (const Json* v = r.optional("status")) plan.status = parseSolveStatus(readString(*v, "status"), "status");
  const Json& ops = requireArray(r.required("operations"), "operations");
  plan.operations.reserve(ops.size());
  for (std::size_t i = 0; i < ops.size(); ++i) {
    JsonObjectReader o(ops[i], "operations[" + std::to_string(i) + "]");
    Operation op;
    op.cell = readIntIn(o.required("cell"), o.fieldPath("cell"), 1, INT_MAX, "must be a positive integer");
    // "pick" and "place" must be present, null meaning none
    if (!ops[i].contains("pick")) throwField(o.fieldPath("pick"), "is missing (use null for none)");
    if (!ops[i].contains("place")) throwField(o.fieldPath("place"), "is missing (use null for none)");
    op.pick = readObjectOrNull(o, "pick");
    op.place = readObjectOrNull(o, "place");
    o.finish();
    plan.operations.push_back(op);
  }
  if (const Json* v = r.optional("cost")) plan.cost = readCost(*v, "cost");
  if (const Json* v = r.optional("stats")) plan.stats = planStatsFromJson(*v, "stats");
  r.finish();
  return plan;
}

Json costToJson(const PlanCost& c) {
  return Json{{"operations", c.operations}, {"distance", c.distance}, {"total", c.total}};
}

Json validationToJson(const ValidationResult& v) {
  Json out{{"valid", v.valid}, {"reason", v.reason}, {"operations", v.operations}};
  if (v.valid) {
    out["cost"] = costToJson(v.cost);
  } else {
    out["cost"] = nullptr;
    out["violation"] = violationName(v.violation);
    out["operation_index"] = v.operation_index;
  }
  return out;
}

Json planToJson(const Plan& plan) {
  Json j;
  j["type"] = "lattice-plan";
  j["planner"] = plan.planner;
  j["status"] = solveStatusName(plan.status);
  Json ops = Json::array();
  const auto obj = [](int o) { return o == kNoObject ? Json(nullptr) : Json(o); };
  for (const Operation& op : plan.operations)
    ops.push_back(Json{{"cell", op.cell}, {"pick", obj(op.pick)}, {"place", obj(op.place)}});
  j["operations"] = std::move(ops);
  j["cost"] = costToJson(plan.cost);
  j["stats"] = planStatsToJson(plan.stats);
  return j;
}

Plan readPlanFile(const std::string& path) {
  return withPath<Plan>(path, [](const Json& j) { return planFromJson(j); });
}

std::string toText(const Json& j) { return j.dump(2) + "\n"; }

}  // namespace rearrange::lattice
