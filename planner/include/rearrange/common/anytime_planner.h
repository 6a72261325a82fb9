#pragma once
// The planner interface both families share, after OMPL and Drake. Every planner is anytime:
//   Plan AnytimePlanner::solve(instance, termination, rng, on_improvement)
// is non-virtual: it restarts the clock, asks the planner whether it takes the instance, runs
// its doSolve(), and assembles the result: status, best plan, its cost (recomputed by the cost
// model), lower bound, times to first and best solution, iterations and the improvement trace.
// doSolve() reports every complete plan it finds through SolveContext::offer(); the context
// keeps the cheapest valid one (each improvement is re-checked by the family's independent
// validator), records the trace, and calls the caller's callback on each improvement.
//
// A family (tabletop/planner.h, lattice/planner.h) is a struct of types and functions:
//   Instance, Plan, Step (one action of a plan), Cost;
//   static std::vector<Step>& steps(Plan&);
//   static Cost cost(const Instance&, const std::vector<Step>&);
//   static std::optional<bool> isValid(const Instance&, const std::vector<Step>&,
//                                      const std::function<bool()>& abandon);
//     (std::nullopt: abandon() turned true before the re-check was done)
//   static double lowerBound(const Instance&);
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/common/rng.h"
#include "rearrange/common/solve_result.h"
#include "rearrange/common/termination.h"

namespace rearrange {

template <class Family>
class AnytimePlanner;

template <class Family>
class SolveContext {
 public:
  using Instance = typename Family::Instance;
  using Plan = typename Family::Plan;
  using Step = typename Family::Step;
  using ImprovementCallback = std::function<void(const Plan& best)>;

  SolveContext(const Instance& instance, const Termination& termination, Rng& rng,
               const ImprovementCallback& on_improvement)
      : instance_(instance), termination_(termination), rng_(rng), on_improvement_(on_improvement) {}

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
  // ("rejected_invalid_plans") and dropped: they are planner bugs the tests look for. An offer
  // whose re-check would end more than kOfferSlackS past the time limit (or after a stop) is
  // dropped as well ("abandoned_offers").
  static constexpr double kOfferSlackS = 0.010;
  bool offer(const std::vector<Step>& steps);
  bool hasSolution() const { return has_solution_; }
  double bestCost() const { return has_solution_ ? best_.cost.total : std::numeric_limits<double>::infinity(); }
  const std::vector<Step>& bestSteps() const { return Family::steps(best_); }

  // Why there is no plan, when the planner knows better than "no plan within the limit"
  // (e.g. its search space ran out without a proof of infeasibility).
  void setMessage(const std::string& message) { best_.stats.message = message; }
  // Whether the search proved its best plan optimal within its model (stats.optimal).
  void setOptimal(bool proved) { best_.stats.optimal = proved; }

  // Planner-specific counters that end up in Plan::stats (e.g. "pruned_states").
  void setCounter(const std::string& key, double value) { counters_[key] = value; }
  void addCounter(const std::string& key, double delta = 1) { counters_[key] += delta; }

 private:
  friend class AnytimePlanner<Family>;
  const Instance& instance_;
  Termination termination_;
  Rng& rng_;
  const ImprovementCallback& on_improvement_;
  std::uint64_t iterations_ = 0;
  Plan best_;
  bool has_solution_ = false;  // the empty plan may be one
  std::map<std::string, double> counters_;
};

template <class Family>
class AnytimePlanner {
 public:
  using Instance = typename Family::Instance;
  using Plan = typename Family::Plan;
  using Context = SolveContext<Family>;
  using ImprovementCallback = typename Context::ImprovementCallback;

  virtual ~AnytimePlanner() = default;
  virtual std::string name() const = 0;

  Plan solve(const Instance& instance, const Termination& termination, Rng& rng,
             const ImprovementCallback& on_improvement = {});

  // The profile its options were resolved with (paper or default), recorded in every plan's
  // stats; Registry::create sets it for planners that declare the profile option.
  void setProfile(std::string profile) { profile_ = std::move(profile); }
  const std::string& profile() const { return profile_; }

 protected:
  // Why this planner cannot take the instance (empty: it can). Gives status invalid_input.
  virtual std::string unsupportedReason(const Instance&) const { return {}; }
  // Runs until done or ctx.shouldStop(). Returns kInfeasible when it proved that no plan
  // exists, kSolved when its search finished, kTimedOut when it was stopped. The final status
  // is solved whenever a plan was offered.
  virtual SolveStatus doSolve(Context& ctx) = 0;

 private:
  std::string profile_;
};

template <class Family>
bool SolveContext<Family>::offer(const std::vector<Step>& steps) {
  const auto cost = Family::cost(instance_, steps);
  if (has_solution_ && !(cost.total < best_.cost.total)) return false;
  // only improvements are re-checked, so offering costs little in the common case; the re-check
  // of a huge plan (10^6 lattice operations: tens of milliseconds) gives up past the limit's
  // slack, so that a plan finished just before the limit cannot carry the run beyond it
  const auto late = [this] {
    return termination_.stopRequested() ||
           (termination_.hasTimeLimit() && elapsedSeconds() > termination_.timeLimitSeconds() + kOfferSlackS);
  };
  const std::optional<bool> valid = Family::isValid(instance_, steps, late);
  if (!valid) {
    addCounter("abandoned_offers");
    return false;
  }
  if (!*valid) {
    addCounter("rejected_invalid_plans");
    return false;
  }
  const double now = elapsedSeconds();
  Family::steps(best_) = steps;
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

template <class Family>
typename Family::Plan AnytimePlanner<Family>::solve(const Instance& instance, const Termination& termination,
                                                    Rng& rng, const ImprovementCallback& on_improvement) {
  Context ctx(instance, termination.restarted(), rng, on_improvement);
  ctx.best_.planner = name();
  ctx.best_.stats.lower_bound = Family::lowerBound(instance);
  ctx.best_.stats.profile = profile_;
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
    if (ctx.has_solution_) status = SolveStatus::kSolved;
    else if (status == SolveStatus::kSolved) status = SolveStatus::kTimedOut;
  }
  out.status = status;
  if (status != SolveStatus::kSolved) {
    Family::steps(out).clear();
    out.cost = {};
    if (out.stats.message.empty())
      out.stats.message = status == SolveStatus::kInfeasible ? "no plan exists" : "no plan within the limit";
  }
  return out;
}

}  // namespace rearrange
