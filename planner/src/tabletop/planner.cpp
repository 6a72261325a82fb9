#include "rearrange/tabletop/planner.h"

#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/validator.h"

namespace rearrange::tabletop {

PlanCost TabletopFamily::cost(const Instance& instance, const std::vector<Action>& actions) {
  return planCost(instance, actions);
}

// tabletop plans are short (a few actions per object): the re-check always runs to its end
std::optional<bool> TabletopFamily::isValid(const Instance& instance, const std::vector<Action>& actions,
                                            const std::function<bool()>&) {
  return validatePlan(instance, actions).valid;
}

double TabletopFamily::lowerBound(const Instance& instance) { return tabletop::lowerBound(instance); }

}  // namespace rearrange::tabletop

template class rearrange::AnytimePlanner<rearrange::tabletop::TabletopFamily>;
