#pragma once
// The independent lattice plan validator. It shares nothing with the planners but the cell
// geometry: it replays the operations on the start arrangement with a k-buffer arm and reports
// the first violation with the index of the operation that caused it, or the plan's cost.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rearrange/lattice/instance.h"
#include "rearrange/lattice/plan.h"

namespace rearrange::lattice {

enum class Violation {
  kNone,
  kInvalidCell,       // the operation's cell is not in 1..rows*cols
  kEmptyOperation,    // neither pick nor place
  kPickNotInCell,     // the picked object is not the one stored in the cell
  kPlaceNotHeld,      // the placed object is not held before the operation
  kCellOccupied,      // a place without a pick into a cell that still holds an object
  kBufferOverflow,    // more than k objects held after the operation
  kStillHeld,         // after the last operation the arm still holds objects
  kFinalNotGoal,      // after the last operation a cell holds the wrong object
};
const char* violationName(Violation v);

struct ValidationResult {
  bool valid = false;
  Violation violation = Violation::kNone;
  int operation_index = -1;  // operation at fault (-1: the final state, or none)
  int cell = -1;             // cell at fault, when there is one
  int object = -1;           // object at fault, when there is one
  std::string reason;        // human-readable; empty when valid
  std::size_t operations = 0;
  PlanCost cost;             // of the replayed operations (valid plans only)
};

ValidationResult validatePlan(const Instance& instance, const std::vector<Operation>& ops);
// The same, polling abandon() about once per 2^14 operations: std::nullopt when it turned true
// (the planners' re-check of a huge plan under a time limit).
std::optional<ValidationResult> validatePlan(const Instance& instance, const std::vector<Operation>& ops,
                                             const std::function<bool()>& abandon);

}  // namespace rearrange::lattice
