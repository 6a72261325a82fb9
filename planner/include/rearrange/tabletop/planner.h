#pragma once
// The tabletop planner interface: the shared anytime interface (common/anytime_planner.h) over
// tabletop instances and plans. A planner derives from Planner and implements name() and
// doSolve(SolveContext&); SolveContext::offer() takes a complete plan as its actions.
#include <string>
#include <vector>

#include "rearrange/common/anytime_planner.h"
#include "rearrange/common/registry.h"
#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/plan.h"

namespace rearrange::tabletop {

struct TabletopFamily {
  using Instance = tabletop::Instance;
  using Plan = tabletop::Plan;
  using Step = Action;
  using Cost = PlanCost;
  static std::vector<Action>& steps(Plan& plan) { return plan.actions; }
  static const std::vector<Action>& steps(const Plan& plan) { return plan.actions; }
  static PlanCost cost(const Instance& instance, const std::vector<Action>& actions);
  static std::optional<bool> isValid(const Instance& instance, const std::vector<Action>& actions,
                                     const std::function<bool()>& abandon);
  static double lowerBound(const Instance& instance);
};

using Planner = AnytimePlanner<TabletopFamily>;
using SolveContext = rearrange::SolveContext<TabletopFamily>;
using ImprovementCallback = SolveContext::ImprovementCallback;
using PlannerRegistry = Registry<Planner>;

// Every tabletop planner, by name (planner/src/tabletop/registry.cpp).
const PlannerRegistry& tabletopPlanners();

// Adds a planner of one's own to tabletopPlanners(): a name, a one-line summary, its typed options
// (rearrange/common/options.h) and a factory. From then on it is listed, created by name,
// re-checked by the validator on every improvement and can be run by `bench` specs. Throws
// std::invalid_argument for a bad or taken name.
void registerPlanner(PlannerRegistry::Entry entry);

}  // namespace rearrange::tabletop

extern template class rearrange::AnytimePlanner<rearrange::tabletop::TabletopFamily>;
