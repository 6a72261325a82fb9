#pragma once
// The lattice planner interface, mirroring tabletop/planner.h (after OMPL and Drake). Every
// planner is anytime:
//   Plan Planner::solve(instance, termination, rng, on_improvement)
// is non-virtual: it restarts the clock, asks the planner whether it takes the instance, runs
// doSolve(), and assembles the result: status, best plan, its cost, lower bound, times to first
// and best solution, iterations and the improvement trace. doSolve() reports every complete plan
// through SolveContext::offer(); the context keeps the cheapest valid one (each improvement is
// re-checked by the independent validator), records the trace and calls the callback.
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rearrange/common/registry.h"
#include "rearrange/common/rng.h"
#include "rearrange/common/termination.h"
#include "rearrange/lattice/instance.h"
#include "rearrange/lattice/plan.h"

namespace rearrange::lattice {

using ImprovementCallback = std::function<void(const Plan& best)>;

class SolveContext {
 public:
  SolveContext(const Instance& instance, const Termination& termination, Rng& rng,
               const ImprovementCallback& on_improvement);

  const Instance& instance() const { return instance_; }
  const Termination& termination() const { return termination_; }
  Rng& rng() { return rng_; }

  void countIteration() { ++iterations_; }
  std::uint64_t iterations() const { return iterations_; }
  bool shouldStop() const { return termination_.shouldStop(iterations_); }
  bool shouldStopNow() const { return termination_.shouldStopNow(); }
  double elapsedSeconds() const { return termination_.elapsedSeconds(); }

  // Offers a complete plan from the start arrangement. It becomes the best when it is valid
  // and strictly cheaper; returns true then. Invalid offers are counted
  // ("rejected_invalid_plans") and dropped: they are planner bugs the tests look for.
  bool offer(const std::vector<Operation>& ops);
  bool hasSolution() const { return has_solution_; }
  double bestCost() const {
    return has_solution_ ? best_.cost.total : std::numeric_limits<double>::infinity();
  }
  const std::vector<Operation>& bestOperations() const { return best_.operations; }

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
  bool has_solution_ = false;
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

// Every lattice planner, by name (planner/src/lattice/registry.cpp).
const PlannerRegistry& latticePlanners();

}  // namespace rearrange::lattice
