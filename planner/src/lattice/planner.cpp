#include "rearrange/lattice/planner.h"

#include "rearrange/lattice/cost.h"
#include "rearrange/lattice/structure.h"
#include "rearrange/lattice/validator.h"

namespace rearrange::lattice {

PlanCost LatticeFamily::cost(const Instance& instance, const std::vector<Operation>& ops) {
  return planCost(instance, ops);
}

std::optional<bool> LatticeFamily::isValid(const Instance& instance, const std::vector<Operation>& ops,
                                           const std::function<bool()>& abandon) {
  const std::optional<ValidationResult> r = validatePlan(instance, ops, abandon);
  if (!r) return std::nullopt;
  return r->valid;
}

double LatticeFamily::lowerBound(const Instance& instance) { return instance.lowerBoundCost(); }

}  // namespace rearrange::lattice

template class rearrange::AnytimePlanner<rearrange::lattice::LatticeFamily>;
