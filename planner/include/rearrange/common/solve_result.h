#pragma once
// What every anytime planner reports besides its plan, in both problem families: the status,
// the improvement trace and the statistics, with their JSON form ("status" and "stats" of a
// plan file, docs/formats.md).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rearrange/common/json_reader.h"

namespace rearrange {

enum class SolveStatus { kSolved, kTimedOut, kInfeasible, kInvalidInput };
const char* solveStatusName(SolveStatus status);
// Throws InputError("FIELD: must be solved, timed_out, infeasible or invalid_input, got ...").
SolveStatus parseSolveStatus(const std::string& text, const std::string& field);

// One improvement of an anytime planner: when, after how many iterations, at what cost.
struct TracePoint {
  double seconds = 0;
  std::uint64_t iteration = 0;
  double cost = 0;
};

struct PlanStats {
  std::uint64_t seed = 0;
  double planning_time_s = 0;
  double time_to_first_s = -1;  // -1: no solution
  double time_to_best_s = -1;
  std::uint64_t iterations = 0;
  double lower_bound = 0;
  std::vector<TracePoint> trace;
  std::map<std::string, double> counters;  // planner-specific figures, by name
  std::string message;                     // why there is no plan, when there is none
  std::string profile;                     // the options' profile (paper, default); empty: none
  std::optional<bool> optimal;             // set by planners that prove optimality (or say they did not)
};

// Strict reading of a "stats" object (every field optional); errors name the field under `path`.
PlanStats planStatsFromJson(const Json& j, const std::string& path);
Json planStatsToJson(const PlanStats& stats);

}  // namespace rearrange
