#pragma once
// A tabletop plan: a sequence of pick-and-place actions, its cost under the instance's robot
// model, and what the planner that made it reports about itself.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/common/solve_result.h"
#include "rearrange/tabletop/geometry.h"

namespace rearrange::tabletop {

struct Action {
  // (a constructor rather than an aggregate, so that {object, pick, place} needs no stands)
  Action() = default;
  Action(int object_id, const Vec2& pick_at, const Vec2& place_at,
         std::optional<Vec2> pick_stand_at = std::nullopt,
         std::optional<Vec2> place_stand_at = std::nullopt)
      : object(object_id), pick(pick_at), place(place_at), pick_stand(std::move(pick_stand_at)),
        place_stand(std::move(place_stand_at)) {}

  int object = 0;  // object id (not index)
  Vec2 pick{0, 0};
  Vec2 place{0, 0};
  // Mobile robots: the boundary points the base stands at for the pick and for the place.
  // Absent, each is the boundary point closest to its location (STRAP's model).
  std::optional<Vec2> pick_stand;
  std::optional<Vec2> place_stand;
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
