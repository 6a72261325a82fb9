// The `opt` planner: dp's plan as the upper bound, then the exact A* of opt_search.cpp.
#include "rearrange/lattice/cost.h"
#include "rearrange/lattice/dp.h"
#include "rearrange/lattice/opt.h"
#include "rearrange/lattice/structure.h"

namespace rearrange::lattice {
namespace {

class OptPlanner final : public Planner {
 public:
  explicit OptPlanner(const PlannerOptions& o)
      : max_cells_(o.getInt("max_cells")), max_states_(o.getInt("max_states")) {}
  std::string name() const override { return "opt"; }

 protected:
  std::string unsupportedReason(const Instance&) const override {
    if (max_cells_ < 0) return "option max_cells: must be >= 0";
    if (max_states_ < 1) return "option max_states: must be >= 1";
    return {};
  }

  SolveStatus doSolve(SolveContext& ctx) override {
    const Instance& inst = ctx.instance();
    const auto stop = [&] { return ctx.shouldStopNow(); };
    ctx.setCounter("proved_optimal", 0);
    ctx.countIteration();
    // the sweep plan first: linear time, a plan in hand when the limit is short
    const auto sweep = sweepPlan(inst, stop);
    if (!sweep) return SolveStatus::kTimedOut;
    ctx.offer(*sweep);
    const DpResult dp = planDp(inst, DpOptions{}, stop);
    if (dp.stopped) return SolveStatus::kTimedOut;
    ctx.offer(dp.operations);
    // dp's merge can lose to the one-buffer plan; the bound is the better of the two
    const std::vector<Operation> single = singleBufferPlan(inst, stop);
    if (!single.empty()) ctx.offer(single);
    if (ctx.shouldStopNow()) return SolveStatus::kTimedOut;
    if (inst.cells() > max_cells_) {
      ctx.setCounter("search_skipped", 1);
      return SolveStatus::kSolved;
    }
    ctx.countIteration();
    const double bound = planDistance(inst, ctx.bestSteps());
    const OptSearchResult r = searchOptimalAtMinOperations(
        inst, bound, static_cast<std::size_t>(max_states_), stop);
    ctx.setCounter("expanded", static_cast<double>(r.expanded));
    ctx.setCounter("stored", static_cast<double>(r.stored));
    if (!r.operations.empty()) ctx.offer(r.operations);
    ctx.setCounter("proved_optimal", r.complete ? 1 : 0);
    if (r.out_of_states) ctx.setCounter("out_of_states", 1);
    return r.complete || r.out_of_states ? SolveStatus::kSolved : SolveStatus::kTimedOut;
  }

 private:
  std::int64_t max_cells_, max_states_;
};

}  // namespace

std::vector<OptionSpec> optOptionSpecs() {
  return {
      {"max_cells", OptionType::kInt, "20",
       "instances with more cells get dp's plan, not searched (proved_optimal 0)"},
      {"max_states", OptionType::kInt, "2000000", "A* stops after storing this many states"},
      profileOptionSpec(),
  };
}

std::unique_ptr<Planner> makeOptPlanner(const PlannerOptions& options) {
  return std::make_unique<OptPlanner>(options);
}

}  // namespace rearrange::lattice
