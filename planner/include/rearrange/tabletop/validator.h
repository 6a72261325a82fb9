#pragma once
// The independent plan validator. It shares nothing with the planners but the geometry
// predicates: it replays the actions on the start arrangement and reports the first violation
// with the index of the action that caused it, or the plan's cost. A mobile robot's stands are
// checked with its own boundary distance, not the stand optimiser's arcs (stands.h).
#include <string>

#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/plan.h"

namespace rearrange::tabletop {

enum class Violation {
  kNone,
  kUnknownObject,      // action names an id that is not in the instance
  kNotAtPick,          // the object is not at the action's pick point
  kPlaceOffTable,      // the place point puts the disk (partly) off the table
  kPlaceOverlaps,      // the place point overlaps another object as it is at that moment
  kNonFinite,          // a pick or place coordinate is NaN or infinite
  kFinalNotGoal,       // after the last action an object is not at its goal
  kStandOnStationary,  // an action gives a stand, but the robot is stationary
  kStandOffBoundary,   // a stand is farther than kPoseTolerance from the table's boundary
  kOutOfReach,         // a pick or place is farther than robot.reach from its stand
};
const char* violationName(Violation v);

struct ValidationResult {
  bool valid = false;
  Violation violation = Violation::kNone;
  int action_index = -1;  // action at fault (-1: the final arrangement, or none)
  int object_id = -1;     // object at fault
  int other_id = -1;      // the object overlapped, for kPlaceOverlaps
  std::string reason;     // human-readable; empty when valid
  std::size_t actions = 0;
  PlanCost cost;          // of the replayed actions (valid plans only)
};

ValidationResult validatePlan(const Instance& instance, const std::vector<Action>& actions);

}  // namespace rearrange::tabletop
