#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/mcts.h"
#include "rearrange/tabletop/mobile_reach.h"
#include "rearrange/tabletop/orla.h"
#include "rearrange/tabletop/strap.h"
#include "rearrange/tabletop/trlb.h"

namespace rearrange::tabletop {

// Adding a planner: one add() line here, with its declared options.
namespace {

PlannerRegistry& registryOfTabletop() {
  static PlannerRegistry registry = [] {
    PlannerRegistry r;
    r.add({"trlb", "TRLB (Gao et al. 2022): fast feasible plan, lazy buffers, first plan", trlbOptionSpecs(), makeTrlbPlanner});
    r.add({"itrlb", "Iterative TRLB: TRLB rerun until the limit, cheapest plan kept", iterativeTrlbOptionSpecs(), makeIterativeTrlbPlanner});
    r.add({"orla", "ORLA* (Gao et al. 2023): lazy A* over arrangements, buffers fixed at deterministic states", orlaOptionSpecs(), makeOrlaPlanner});
    r.add({"mcts", "MCTS baseline: robot configuration in the state, Huang et al. reward, cheapest rollout plan", mctsOptionSpecs(), makeMctsPlanner});
    r.add({"strap", "STRAP (Hu et al. 2025): A* over robot + object poses, TRLB goal attempts, plan refinement", strapOptionSpecs(), static_cast<std::unique_ptr<Planner> (*)(const PlannerOptions&)>(makeStrapPlanner)});
    r.add({"mobile-reach", "Ours after Hu et al. 2025: A* with the base's stand in the state, several actions per stand within robot.reach", mobileReachOptionSpecs(), static_cast<std::unique_ptr<Planner> (*)(const PlannerOptions&)>(makeMobileReachPlanner)});
    return r;
  }();
  return registry;
}

}  // namespace

const PlannerRegistry& tabletopPlanners() { return registryOfTabletop(); }

void registerPlanner(PlannerRegistry::Entry entry) { registryOfTabletop().add(std::move(entry)); }

}  // namespace rearrange::tabletop
