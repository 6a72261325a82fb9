// The single-buffer cycle-following planners `single` and `sweep`. Both reach N = N*; they
// differ in how cycles are chained (see cycle_following.h). They use one buffer whatever k is.
#include "rearrange/lattice/cycle_following.h"
#include "rearrange/lattice/dp.h"
#include "rearrange/lattice/planners.h"
#include "rearrange/lattice/structure.h"

namespace rearrange::lattice {
namespace {

class SweepPlanner final : public Planner {
 public:
  std::string name() const override { return "sweep"; }

 protected:
  SolveStatus doSolve(SolveContext& ctx) override {
    ctx.countIteration();
    const auto plan = sweepPlan(ctx.instance(), [&] { return ctx.shouldStopNow(); });
    if (!plan) return SolveStatus::kTimedOut;
    ctx.offer(*plan);
    return SolveStatus::kSolved;
  }
};

class SinglePlanner final : public Planner {
 public:
  std::string name() const override { return "single"; }

 protected:
  SolveStatus doSolve(SolveContext& ctx) override {
    const Instance& inst = ctx.instance();
    const auto stop = [&] { return ctx.shouldStopNow(); };
    // every stage polls the stop inside (cycles, splicing, emission); only the re-check of an
    // offered plan runs to its end (about 20 ms for a 1000 x 1000 lattice)
    const auto polled = nonTrivialCycles(inst, stop);
    if (!polled) return SolveStatus::kTimedOut;
    const std::vector<Cycle>& cycles = *polled;
    ctx.setCounter("cycles", static_cast<double>(cycles.size()));
    // a plan in hand before the slower splicing, so an early stop still returns one
    ctx.countIteration();
    if (ctx.shouldStopNow()) return SolveStatus::kTimedOut;
    const auto sweep = emitSpliceTree(inst, cycles, sweepTree(cycles), stop);
    if (!sweep) return SolveStatus::kTimedOut;
    ctx.offer(*sweep);
    if (ctx.shouldStop()) return SolveStatus::kTimedOut;
    ctx.countIteration();
    if (inst.isOneDimensional()) {
      const SpliceTree tree = optimalTree1D(inst, cycles);
      const auto ops = emitSpliceTree(inst, cycles, tree, stop);
      if (!ops) return SolveStatus::kTimedOut;
      ctx.offer(*ops);
      return SolveStatus::kSolved;
    }
    const auto tree = arborescenceTree(inst, cycles, stop);
    if (!tree) return SolveStatus::kTimedOut;
    const auto ops = emitSpliceTree(inst, cycles, *tree, stop);
    if (!ops) return SolveStatus::kTimedOut;
    ctx.offer(*ops);
    return SolveStatus::kSolved;
  }
};

}  // namespace

std::unique_ptr<Planner> makeSinglePlanner(const PlannerOptions&) { return std::make_unique<SinglePlanner>(); }
std::unique_ptr<Planner> makeSweepPlanner(const PlannerOptions&) { return std::make_unique<SweepPlanner>(); }

}  // namespace rearrange::lattice
