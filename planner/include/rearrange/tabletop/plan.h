#pragma once
// A tabletop plan: a sequence of pick-and-place actions, its cost under the instance's robot
// model, and what the planner that made it reports about itself.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "rearrange/common/solve_result.h"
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

// Status, trace and statistics are shared with the lattice family.
using rearrange::parseSolveStatus;
using rearrange::PlanStats;
using rearrange::SolveStatus;
using rearrange::solveStatusName;
using rearrange::TracePoint;

struct Plan {
  std::string planner;
  SolveStatus status = SolveStatus::kSolved;
  std::vector<Action> actions;
  PlanCost cost;
  PlanStats stats;
};

}  // namespace rearrange::tabletop
