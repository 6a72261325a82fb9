#pragma once
// A lattice plan: a sequence of pick-n-swap operations, its cost, and what the planner that made
// it reports about itself. At `cell` the stored object `pick` (or none) is lifted and the held
// object `place` (or none) is put down; both set is a pick-n-swap.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace rearrange::lattice {

// "No object" in Operation::pick and Operation::place (objects are numbered from 1).
constexpr int kNoObject = 0;

struct Operation {
  int cell = 0;            // 1..rows*cols
  int pick = kNoObject;    // object lifted from the cell, or kNoObject
  int place = kNoObject;   // held object put into the cell, or kNoObject
};

inline bool operator==(const Operation& a, const Operation& b) {
  return a.cell == b.cell && a.pick == b.pick && a.place == b.place;
}

struct PlanCost {
  std::int64_t operations = 0;  // N
  double distance = 0;          // rest -> first -> ... -> last -> rest, in cell units
  double total = 0;             // pick_swap_cost * N + travel_cost * distance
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
  std::vector<Operation> operations;
  PlanCost cost;
  PlanStats stats;
};

}  // namespace rearrange::lattice
