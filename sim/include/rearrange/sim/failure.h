#pragma once
// What went wrong in an executed episode, in one log shared by both executors.
#include <iosfwd>
#include <string>

namespace rearrange::sim {

enum class FailureKind {
  kUnreachable,       // a pose outside the arm's workspace (IK error above 5 mm): nothing moved
  kIkFailed,          // IK did not converge near a reachable pose
  kGraspFailed,       // the cup found no object where it descended
  kObjectDropped,     // a held object left the cup, or the vacuum was lost
  kCollision,         // the robot or a held object touched something it does not handle
  kPhysicsDiverged,   // non-finite or exploding state
  kInvalidAction,     // tabletop: the plan's action cannot be attempted (unknown object, NaN)
  kInvalidOperation,  // lattice: the plan's operation cannot be attempted
  kCellOccupied,      // lattice: a place into a cell that holds an object
  kWrongObject,       // lattice: the cell holds another object than the plan picks
  kTimeLimit,         // lattice: the wall-clock limit ran out
  kReplanFailed,      // closed loop: no re-plan after a failure
};

// The report's name of a kind ("unreachable", "ik_failed", ...).
const char* failureKindName(FailureKind kind);
std::ostream& operator<<(std::ostream& out, FailureKind kind);

struct Failure {
  int action = -1;  // the plan's action (lattice: operation) index; -1: not tied to one
  FailureKind kind = FailureKind::kInvalidAction;
  std::string message;
  bool recovered = false;  // closed loop: re-planned or corrected past it
};

}  // namespace rearrange::sim
