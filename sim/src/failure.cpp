#include "rearrange/sim/failure.h"

#include <ostream>

namespace rearrange::sim {

const char* failureKindName(FailureKind kind) {
  switch (kind) {
    case FailureKind::kUnreachable: return "unreachable";
    case FailureKind::kIkFailed: return "ik_failed";
    case FailureKind::kGraspFailed: return "grasp_failed";
    case FailureKind::kObjectDropped: return "object_dropped";
    case FailureKind::kCollision: return "collision";
    case FailureKind::kPhysicsDiverged: return "physics_diverged";
    case FailureKind::kInvalidAction: return "invalid_action";
    case FailureKind::kInvalidOperation: return "invalid_operation";
    case FailureKind::kCellOccupied: return "cell_occupied";
    case FailureKind::kWrongObject: return "wrong_object";
    case FailureKind::kTimeLimit: return "time_limit";
    case FailureKind::kReplanFailed: return "replan_failed";
  }
  return "unknown";
}

std::ostream& operator<<(std::ostream& out, FailureKind kind) { return out << failureKindName(kind); }

}  // namespace rearrange::sim
