#pragma once
// A lattice plan: a sequence of pick-n-swap operations, its cost, and what the planner that made
// it reports about itself. At `cell` the stored object `pick` (or none) is lifted and the held
// object `place` (or none) is put down; both set is a pick-n-swap.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "rearrange/common/solve_result.h"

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

// Status, trace and statistics are shared with the tabletop family.
using rearrange::parseSolveStatus;
using rearrange::PlanStats;
using rearrange::SolveStatus;
using rearrange::solveStatusName;
using rearrange::TracePoint;

struct Plan {
  std::string planner;
  SolveStatus status = SolveStatus::kSolved;
  std::vector<Operation> operations;
  PlanCost cost;
  PlanStats stats;
};

}  // namespace rearrange::lattice
