#pragma once
// The tabletop planner interface, after OMPL and Drake. Every planner is anytime:
//   Plan Planner::solve(instance, termination, rng, on_improvement)
// is non-virtual: it restarts the clock, checks the instance, runs the planner's doSolve(),
// and assembles the result: status, best plan, its cost (recomputed by the cost model), lower
// bound, times to first and best solution, iterations and the improvement trace.
// A planner's doSolve() reports every complete plan it finds through SolveContext::offer();
// the context keeps the cheapest valid one (each candidate is re-checked by the independent
// validator), records the trace, and calls the caller's callback on each improvement.
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rearrange/common/registry.h"
#include "rearrange/common/rng.h"
#include "rearrange/common/termination.h"
#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/plan.h"

namespace rearrange::tabletop {

using ImprovementCallback = std::function<void(const Plan& best)>;

class SolveContext {
 public:
  SolveContext(const Instance& instance, const Termination& termination, Rng& rng,
               const ImprovementCallback& on_improvement);

  const Instance& instance() const { return instance_; }
  const Termination& termination() const { return termination_; }
  Rng& rng() { return rng_; }

  // Counts one iteration of the planner's main loop.
  void countIteration() { ++iterations_; }
  std::uint64_t iterations() const { return iterations_; }
  // True when the planner must stop (time, iteration budget or stop flag).
  bool shouldStop() const { return termination_.shouldStop(iterations_); }
  // For loops inside one iteration (sampling, search): time and stop flag only.
  bool shouldStopNow() const { return termination_.shouldStopNow(); }
  double elapsedSeconds() const { return termination_.elapsedSeconds(); }

  // Offers a complete plan from the start arrangement. It becomes the best when it is valid
  // and strictly cheaper; returns true then. Invalid offers are counted in the stats
  // ("rejected_invalid_plans") and dropped: they are planner bugs the tests look for.
  bool offer(const std::vector<Action>& actions);
  bool hasSolution() const { return !best_.actions.empty() || best_found_empty_; }
  double bestCost() const {
    return hasSolution() ? best_.cost.total : std::numeric_limits<double>::infinity();
  }
  const std::vector<Action>& bestActions() const { return best_.actions; }

  // Why there is no plan, when the planner knows better than "no plan within the limit"
  // (e.g. its search space ran out without a proof of infeasibility).
  void setMessage(const std::string& message) { best_.stats.message = message; }

  // Planner-specific counters that end up in Plan::stats (e.g. "pruned_states").
  void setCounter(const std::string& key, double value) { counters_[key] = value; }
  void addCounter(const std::string& key, double delta = 1) { counters_[key] += delta; }

 private:
  friend class Planner;
  const Instance& instance_;
  Termination termination_;
  Rng& rng_;
  const ImprovementCallback& on_improvement_;
  std::uint64_t iterations_ = 0;
  Plan best_;
  bool best_found_empty_ = false;  // the instance is solved by the empty plan
  std::map<std::string, double> counters_;
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;

  Plan solve(const Instance& instance, const Termination& termination, Rng& rng,
             const ImprovementCallback& on_improvement = {});

 protected:
  // Why this planner cannot take the instance (empty: it can). Gives status invalid_input.
  virtual std::string unsupportedReason(const Instance&) const { return {}; }
  // Runs until done or ctx.shouldStop(). Returns kInfeasible when it proved that no plan
  // exists, kSolved when its search finished, kTimedOut when it was stopped. The final status
  // is solved whenever a plan was offered.
  virtual SolveStatus doSolve(SolveContext& ctx) = 0;
};

using PlannerRegistry = Registry<Planner>;

// Every tabletop planner, by name (planner/src/tabletop/registry.cpp).
const PlannerRegistry& tabletopPlanners();

}  // namespace rearrange::tabletop
