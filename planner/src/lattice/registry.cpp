#include "rearrange/lattice/dp.h"
#include "rearrange/lattice/mcts.h"
#include "rearrange/lattice/opt.h"
#include "rearrange/lattice/planner.h"
#include "rearrange/lattice/planners.h"

namespace rearrange::lattice {

// Adding a planner: one add() line here, with its declared options.
namespace {

PlannerRegistry& registryOfLattice() {
  static PlannerRegistry registry = [] {
    PlannerRegistry r;
    r.add({"single",
           "one buffer, N = N*: 1D cycle following with cycle switching (optimal distance D*_1); "
           "2D cycle following with arborescence splicing",
           withProfile({}),
           makeSinglePlanner});
    r.add({"sweep", "one buffer, N = N*: cycle following without switching (the baseline)", withProfile({}),
           makeSweepPlanner});
    r.add({"dp", "DP-MBLR, N = N*: cycle assignment ILP (GLPK), per-buffer cycle following, DP merge of the k sequences", dpOptionSpecs(), makeDpPlanner});
    r.add({"opt", "OPT-MBLR, N = N*: exact least travel by A* over entries, interleavings and parking (small m)", optOptionSpecs(), makeOptPlanner});
    r.add({"mcts", "MCTS-MBLR: Monte Carlo tree search for the weighted cost c_p N + c_t D (may use N > N*); anytime", mctsOptionSpecs(), makeMctsPlanner});
    return r;
  }();
  return registry;
}

}  // namespace

const PlannerRegistry& latticePlanners() { return registryOfLattice(); }

void registerPlanner(PlannerRegistry::Entry entry) { registryOfLattice().add(std::move(entry)); }

}  // namespace rearrange::lattice
