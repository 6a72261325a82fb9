#include "rearrange/lattice/planner.h"
#include "rearrange/lattice/planners.h"

namespace rearrange::lattice {

// Adding a planner: one add() line here, with its declared options.
const PlannerRegistry& latticePlanners() {
  static const PlannerRegistry registry = [] {
    PlannerRegistry r;
    r.add({"single",
           "one buffer, N = N*: 1D cycle following with cycle switching (optimal distance D*_1); "
           "2D cycle following with arborescence splicing",
           {},
           makeSinglePlanner});
    r.add({"sweep", "one buffer, N = N*: cycle following without switching (the baseline)", {},
           makeSweepPlanner});
    return r;
  }();
  return registry;
}

}  // namespace rearrange::lattice
