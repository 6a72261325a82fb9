#include "rearrange/lattice/plan.h"

#include "rearrange/common/input_error.h"

namespace rearrange::lattice {

const char* solveStatusName(SolveStatus status) {
  switch (status) {
    case SolveStatus::kSolved: return "solved";
    case SolveStatus::kTimedOut: return "timed_out";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kInvalidInput: return "invalid_input";
  }
  return "?";
}

SolveStatus parseSolveStatus(const std::string& text, const std::string& field) {
  for (SolveStatus s : {SolveStatus::kSolved, SolveStatus::kTimedOut, SolveStatus::kInfeasible,
                        SolveStatus::kInvalidInput})
    if (text == solveStatusName(s)) return s;
  throw InputError(field + ": must be solved, timed_out, infeasible or invalid_input, got \"" + text + "\"");
}

}  // namespace rearrange::lattice
