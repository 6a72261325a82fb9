#include "rearrange/tabletop/planner.h"

namespace rearrange::tabletop {

// Adding a planner: one add() line here, with its declared options.
const PlannerRegistry& tabletopPlanners() {
  static const PlannerRegistry registry = [] {
    PlannerRegistry r;
    return r;
  }();
  return registry;
}

}  // namespace rearrange::tabletop
