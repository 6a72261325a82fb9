#pragma once
// Standing positions of a mobile base (issue 16). The base performs each pick and each place
// from a point of the table's boundary, an action's pick_stand and place_stand, which must lie
// within robot.reach of the location; its travel runs along the perimeter between consecutive
// stands (cost.h). optimizeStands() chooses, for a fixed action sequence, the stands that
// minimise the base's travel: an exact dynamic programme over the ends of the reachable arcs.
#include <string>
#include <vector>

#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/plan.h"

namespace rearrange::tabletop {

// A piece of the table's boundary: from perimeter coordinate `from` (counter-clockwise from
// (0, 0), as perimeterCoordinate) for `length`, possibly across the origin.
struct BoundaryArc {
  double from = 0;
  double length = 0;
};

// The boundary point at perimeter coordinate s, taken modulo the perimeter.
Vec2 boundaryPoint(const Table& table, double s);

// The boundary within `reach` (Euclidean) of p: disjoint arcs in increasing `from`; one arc of
// the whole perimeter (from 0) when all of it is within reach; none when no point is.
std::vector<BoundaryArc> reachableArcs(const Table& table, const Vec2& p, double reach);

struct StandsResult {
  bool feasible = false;        // some stand reaches every location
  std::vector<Action> actions;  // the input's actions with their stands (feasible only)
  PlanCost cost;                // planCost of `actions` (feasible only)
  int action_index = -1;        // infeasible: the first action with a location no stand reaches
  std::string reason;           // infeasible: which location, and why
};

// The stands that minimise the base's travel for the given action sequence, every location
// within robot.reach of its stand. Every action gets pick_stand and place_stand, except that the
// input is returned as it is when it already satisfies the reach and costs no more (so the
// result never costs more than a plan whose stands are feasible). Without robot.reach the arm
// reaches everything from anywhere: every stand is where the base starts and travel is 0.
// The actions are not checked otherwise (that is the validator's job). Throws
// std::invalid_argument for a stationary robot, which has no stands.
StandsResult optimizeStands(const Instance& instance, const std::vector<Action>& actions);

// The instance as today's closest-point model has it: robot.reach removed.
Instance withoutReach(const Instance& instance);

// A plan made on withoutReach(instance), given the stands optimizeStands() chooses on `instance`:
// its cost is then the reach model's, and so is its lower bound; a certificate of optimality
// (stats.optimal, certified_lower_bound, optimality_gap) was of the other model and is dropped.
// Throws InputError with optimizeStands()'s reason when no stand reaches some location.
Plan withOptimalStands(const Instance& instance, Plan plan);

}  // namespace rearrange::tabletop
