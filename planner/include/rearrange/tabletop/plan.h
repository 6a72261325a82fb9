#pragma once
// A tabletop plan: a sequence of pick-and-place actions, its cost under the instance's robot
// model, and what the planner that made it reports about itself.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "rearrange/tabletop/geometry.h"

namespace rearrange::tabletop {

struct Action {
  int object = 0;  // object id (not index)
  Vec2 pick{0, 0};
  Vec2 place{0, 0};
};

struct PlanCost {
  double travel = 0;        // sum of robot travel, in the instance's units
  double manipulation = 0;  // MC * number of actions
  double total = 0;
};

// One improvement of an anytime planner: when, after how many iterations, at what cost.
struct TracePoint {
  double seconds = 0;
  std::uint64_t iteration = 0;
  double cost = 0;
};

enum class SolveStatus { kSolved, kTimedOut, kInfeasible, kInvalidInput };
const char* solveStatusName(SolveStatus status);
// Throws InputError for unknown names.
SolveStatus parseSolveStatus(const std::string& text, const std::string& field);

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
};

struct Plan {
  std::string planner;
  SolveStatus status = SolveStatus::kSolved;
  std::vector<Action> actions;
  PlanCost cost;
  PlanStats stats;
};

}  // namespace rearrange::tabletop
