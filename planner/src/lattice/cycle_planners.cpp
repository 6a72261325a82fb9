// The single-buffer cycle-following planners `single` and `sweep`. Both reach N = N*; they
// differ in how cycles are chained (see cycle_following.h). They use one buffer whatever k is.
#include "rearrange/lattice/cycle_following.h"
#include "rearrange/lattice/planners.h"
#include "rearrange/lattice/structure.h"

namespace rearrange::lattice {
namespace {

class SweepPlanner final : public Planner {
 public:
  std::string name() const override { return "sweep"; }

 protected:
  SolveStatus doSolve(SolveContext& ctx) override {
    const std::vector<Cycle> cycles = nonTrivialCycles(ctx.instance());
    ctx.countIteration();
    ctx.offer(emitSpliceTree(ctx.instance(), cycles, sweepTree(cycles)));
    return SolveStatus::kSolved;
  }
};

class SinglePlanner final : public Planner {
 public:
  std::string name() const override { return "single"; }

 protected:
  SolveStatus doSolve(SolveContext& ctx) override {
    const Instance& inst = ctx.instance();
    const std::vector<Cycle> cycles = nonTrivialCycles(inst);
    ctx.setCounter("cycles", static_cast<double>(cycles.size()));
    // a plan in hand before the slower splicing, so an early stop still returns one
    ctx.countIteration();
    ctx.offer(emitSpliceTree(inst, cycles, sweepTree(cycles)));
    if (ctx.shouldStop()) return SolveStatus::kTimedOut;
    ctx.countIteration();
    if (inst.isOneDimensional()) {
      ctx.offer(emitSpliceTree(inst, cycles, optimalTree1D(inst, cycles)));
      return SolveStatus::kSolved;
    }
    const auto tree = arborescenceTree(inst, cycles, [&] { return ctx.shouldStopNow(); });
    if (!tree) return SolveStatus::kTimedOut;
    ctx.offer(emitSpliceTree(inst, cycles, *tree));
    return SolveStatus::kSolved;
  }
};

}  // namespace

std::unique_ptr<Planner> makeSinglePlanner(const PlannerOptions&) { return std::make_unique<SinglePlanner>(); }
std::unique_ptr<Planner> makeSweepPlanner(const PlannerOptions&) { return std::make_unique<SweepPlanner>(); }

}  // namespace rearrange::lattice
