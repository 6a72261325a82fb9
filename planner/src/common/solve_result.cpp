#include "rearrange/common/solve_result.h"

namespace rearrange {
namespace {

std::uint64_t readCount(const Json& v, const std::string& path) {
  const std::int64_t x = readInteger(v, path);
  if (x < 0) throwFieldValue(path, "must be a non-negative integer", v);
  return static_cast<std::uint64_t>(x);
}

double readOptionalNumber(JsonObjectReader& r, const char* key, double fallback) {
  const Json* v = r.optional(key);
  return v ? readFiniteNumber(*v, r.fieldPath(key)) : fallback;
}

}  // namespace

const char* solveStatusName(SolveStatus status) {
  switch (status) {
    case SolveStatus::kSolved: return "solved";
    case SolveStatus::kTimedOut: return "timed_out";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kInvalidInput: return "invalid_input";
  }
  return "?";
}

SolveStatus parseSolveStatus(const std::string& text, const std::string& field) {
  for (SolveStatus s : {SolveStatus::kSolved, SolveStatus::kTimedOut, SolveStatus::kInfeasible,
                        SolveStatus::kInvalidInput})
    if (text == solveStatusName(s)) return s;
  throw InputError(field + ": must be solved, timed_out, infeasible or invalid_input, got \"" + text + "\"");
}

PlanStats planStatsFromJson(const Json& j, const std::string& path) {
  JsonObjectReader r(j, path);
  PlanStats s;
  if (const Json* v = r.optional("seed")) {
    // seeds use the whole unsigned 64-bit range
    if (!v->is_number_unsigned() && !(v->is_number_integer() && v->get<std::int64_t>() >= 0))
      throwFieldValue(r.fieldPath("seed"), "must be a non-negative integer", *v);
    s.seed = v->get<std::uint64_t>();
  }
  s.planning_time_s = readOptionalNumber(r, "planning_time_s", 0);
  s.time_to_first_s = readOptionalNumber(r, "time_to_first_s", -1);
  s.time_to_best_s = readOptionalNumber(r, "time_to_best_s", -1);
  if (const Json* v = r.optional("iterations")) s.iterations = readCount(*v, r.fieldPath("iterations"));
  s.lower_bound = readOptionalNumber(r, "lower_bound", 0);
  if (const Json* v = r.optional("trace")) {
    requireArray(*v, r.fieldPath("trace"));
    for (std::size_t i = 0; i < v->size(); ++i) {
      const std::string p = r.elementPath("trace", i);
      const Json& e = requireArray((*v)[i], p, 3);
      TracePoint t;
      t.seconds = readFiniteNumber(e[0], p + "[0]");
      t.iteration = readCount(e[1], p + "[1]");
      t.cost = readFiniteNumber(e[2], p + "[2]");
      s.trace.push_back(t);
    }
  }
  if (const Json* v = r.optional("counters")) {
    JsonObjectReader c(*v, r.fieldPath("counters"));
    for (auto it = v->begin(); it != v->end(); ++it)
      s.counters[it.key()] = readFiniteNumber(c.required(it.key().c_str()), c.fieldPath(it.key().c_str()));
  }
  if (const Json* v = r.optional("message")) s.message = readString(*v, r.fieldPath("message"));
  if (const Json* v = r.optional("profile")) s.profile = readString(*v, r.fieldPath("profile"));
  if (const Json* v = r.optional("optimal")) s.optimal = readBool(*v, r.fieldPath("optimal"));
  r.finish();
  return s;
}

Json planStatsToJson(const PlanStats& s) {
  Json trace = Json::array();
  for (const TracePoint& t : s.trace) trace.push_back(Json::array({t.seconds, t.iteration, t.cost}));
  Json stats = {{"seed", s.seed},
                {"planning_time_s", s.planning_time_s},
                {"time_to_first_s", s.time_to_first_s},
                {"time_to_best_s", s.time_to_best_s},
                {"iterations", s.iterations},
                {"lower_bound", s.lower_bound},
                {"trace", std::move(trace)}};
  if (!s.counters.empty()) stats["counters"] = s.counters;
  if (!s.message.empty()) stats["message"] = s.message;
  if (!s.profile.empty()) stats["profile"] = s.profile;
  if (s.optimal) stats["optimal"] = *s.optimal;
  return stats;
}

}  // namespace rearrange
