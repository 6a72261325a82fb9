#pragma once
// Re-planning from what the robot sees (closed_loop.h): the instance with every object's start
// moved to its observed position and the robot's start moved to where it stands, solved by a
// registered planner under a deterministic iteration budget.
#include <optional>
#include <string>
#include <vector>

#include "rearrange/sim/closed_loop.h"
#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/plan.h"

namespace rearrange::sim {

struct ReplanOutcome {
  std::optional<tabletop::Plan> plan;  // a solved plan, or none
  std::string status;                  // solveStatusName, or "error: ..." when nothing could be planned
  double planning_time_s = 0;
};

// seen: every object's observed centre by instance index (instance units); robot_at: where the
// robot's cost model starts (the tool point for the stationary arm, the base's point for the
// mobile one). Never throws for what the robot sees: an observed arrangement that is not a valid
// start (overlapping or off the table) is an "error: ..." outcome.
ReplanOutcome replanFromObserved(const tabletop::Instance& instance, const std::vector<tabletop::Vec2>& seen,
                                 const tabletop::Vec2& robot_at, const ClosedLoopDef& def);

}  // namespace rearrange::sim
