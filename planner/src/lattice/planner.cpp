#include "rearrange/lattice/planner.h"

#include "rearrange/lattice/cost.h"
#include "rearrange/lattice/structure.h"
#include "rearrange/lattice/validator.h"

namespace rearrange::lattice {

SolveContext::SolveContext(const Instance& instance, const Termination& termination, Rng& rng,
                           const ImprovementCallback& on_improvement)
    : instance_(instance), termination_(termination), rng_(rng), on_improvement_(on_improvement) {}

bool SolveContext::offer(const std::vector<Operation>& ops) {
  const PlanCost cost = planCost(instance_, ops);
  if (has_solution_ && !(cost.total < best_.cost.total)) return false;
  // only improvements are re-checked, so offering costs little in the common case
  const ValidationResult v = validatePlan(instance_, ops);
  if (!v.valid) {
    addCounter("rejected_invalid_plans");
    return false;
  }
  const double now = elapsedSeconds();
  best_.operations = ops;
  best_.cost = cost;
  has_solution_ = true;
  if (best_.stats.time_to_first_s < 0) best_.stats.time_to_first_s = now;
  best_.stats.time_to_best_s = now;
  best_.stats.trace.push_back(TracePoint{now, iterations_, cost.total});
  if (on_improvement_) {
    best_.stats.iterations = iterations_;
    on_improvement_(best_);
  }
  return true;
}

Plan Planner::solve(const Instance& instance, const Termination& termination, Rng& rng,
                    const ImprovementCallback& on_improvement) {
  SolveContext ctx(instance, termination.restarted(), rng, on_improvement);
  ctx.best_.planner = name();
  ctx.best_.stats.lower_bound = lowerBounds(instance).cost;
  SolveStatus status;
  const std::string unsupported = unsupportedReason(instance);
  if (!unsupported.empty()) {
    status = SolveStatus::kInvalidInput;
    ctx.best_.stats.message = unsupported;
  } else {
    status = doSolve(ctx);
  }
  Plan out = std::move(ctx.best_);
  out.stats.planning_time_s = ctx.elapsedSeconds();
  out.stats.iterations = ctx.iterations_;
  out.stats.counters = std::move(ctx.counters_);
  if (status != SolveStatus::kInvalidInput) {
    if (ctx.hasSolution()) status = SolveStatus::kSolved;
    else if (status == SolveStatus::kSolved) status = SolveStatus::kTimedOut;
  }
  out.status = status;
  if (status != SolveStatus::kSolved) {
    out.operations.clear();
    out.cost = PlanCost{};
    if (out.stats.message.empty())
      out.stats.message = status == SolveStatus::kInfeasible ? "no plan exists" : "no plan within the limit";
  }
  return out;
}

}  // namespace rearrange::lattice
