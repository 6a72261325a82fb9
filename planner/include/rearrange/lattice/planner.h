#pragma once
// The lattice planner interface: the shared anytime interface (common/anytime_planner.h) over
// lattice instances and plans. A planner derives from Planner and implements name() and
// doSolve(SolveContext&); SolveContext::offer() takes a complete plan as its operations.
#include <string>
#include <vector>

#include "rearrange/common/anytime_planner.h"
#include "rearrange/common/registry.h"
#include "rearrange/lattice/instance.h"
#include "rearrange/lattice/plan.h"

namespace rearrange::lattice {

struct LatticeFamily {
  using Instance = lattice::Instance;
  using Plan = lattice::Plan;
  using Step = Operation;
  using Cost = PlanCost;
  static std::vector<Operation>& steps(Plan& plan) { return plan.operations; }
  static const std::vector<Operation>& steps(const Plan& plan) { return plan.operations; }
  static PlanCost cost(const Instance& instance, const std::vector<Operation>& ops);
  static std::optional<bool> isValid(const Instance& instance, const std::vector<Operation>& ops,
                                     const std::function<bool()>& abandon);
  static double lowerBound(const Instance& instance);
};

using Planner = AnytimePlanner<LatticeFamily>;
using SolveContext = rearrange::SolveContext<LatticeFamily>;
using ImprovementCallback = SolveContext::ImprovementCallback;
using PlannerRegistry = Registry<Planner>;

// Every lattice planner, by name (planner/src/lattice/registry.cpp).
const PlannerRegistry& latticePlanners();

// Adds a planner of one's own to latticePlanners(): a name, a one-line summary, its typed options
// (rearrange/common/options.h) and a factory. From then on it is listed, created by name,
// re-checked by the validator on every improvement and can be run by `bench` specs. Throws
// std::invalid_argument for a bad or taken name.
void registerPlanner(PlannerRegistry::Entry entry);

}  // namespace rearrange::lattice

extern template class rearrange::AnytimePlanner<rearrange::lattice::LatticeFamily>;
