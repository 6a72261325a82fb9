// Lattice `mcts` (MCTS-MBLR): valid plans for both cost ratios of the paper, anytime (the trace
// never increases), deterministic for a seed, and plans with N > N* when travel dominates.
#include <gtest/gtest.h>

#include <numeric>

#include "rearrange/lattice/generator.h"
#include "lattice/mcts_state.h"
#include "rearrange/lattice/planner.h"
#include "rearrange/lattice/structure.h"
#include "rearrange/lattice/validator.h"

namespace rearrange::lattice {
namespace {

Instance make(int rows, int cols, std::vector<int> start, int k, double cp, double ct) {
  InstanceDef d;
  d.rows = rows;
  d.cols = cols;
  d.buffers = k;
  d.pick_swap_cost = cp;
  d.travel_cost = ct;
  d.goal.resize(start.size());
  std::iota(d.goal.begin(), d.goal.end(), 1);
  d.start = std::move(start);
  return Instance::create(std::move(d));
}

Plan run(const Instance& inst, std::uint64_t seed, std::vector<std::string> opts = {},
         std::uint64_t iterations = 400) {
  Rng rng(seed);
  return latticePlanners().create("mcts", opts)->solve(inst, Termination::iterations(iterations), rng);
}

void expectValid(const Plan& p, const Instance& inst) {
  ASSERT_EQ(p.status, SolveStatus::kSolved) << p.stats.message;
  const ValidationResult v = validatePlan(inst, p.operations);
  ASSERT_TRUE(v.valid) << v.reason;
  EXPECT_EQ(p.cost.operations, v.cost.operations);
  EXPECT_DOUBLE_EQ(p.cost.total, v.cost.total);
  EXPECT_EQ(p.stats.counters.count("rejected_invalid_plans"), 0u);
  EXPECT_GE(p.cost.total, p.stats.lower_bound - 1e-6);
  // anytime: every reported plan is cheaper than the one before, and later
  for (std::size_t i = 1; i < p.stats.trace.size(); ++i) {
    EXPECT_LT(p.stats.trace[i].cost, p.stats.trace[i - 1].cost);
    EXPECT_GE(p.stats.trace[i].seconds, p.stats.trace[i - 1].seconds);
    EXPECT_GE(p.stats.trace[i].iteration, p.stats.trace[i - 1].iteration);
  }
  ASSERT_FALSE(p.stats.trace.empty());
  EXPECT_DOUBLE_EQ(p.stats.trace.back().cost, p.cost.total);
}

TEST(LatticeMcts, ValidForBothCostRatiosAndAnytime) {
  Rng gen(21);
  for (int trial = 0; trial < 16; ++trial) {
    const bool two_d = trial % 2;
    const double ct = trial % 4 < 2 ? 1.0 : 1e5;  // c_p : c_t = 1 : 1 and 1 : 1e5
    GeneratorDef def = two_d ? GeneratorDef{3, 4, 2, 1, ct} : GeneratorDef{1, 10, 2 + trial % 3, 1, ct};
    const Instance inst = generateInstance(def, gen);
    for (const char* warm : {"warm_start=true", "warm_start=false"}) {
      const Plan p = run(inst, 5, {warm});
      expectValid(p, inst);
    }
  }
}

TEST(LatticeMcts, SearchAloneImprovesOnItsFirstRollout) {
  Rng gen(2);
  const Instance inst = generateInstance(GeneratorDef{1, 12, 2, 1, 1}, gen);
  const Plan p = run(inst, 3, {"warm_start=false"}, 2000);
  expectValid(p, inst);
  EXPECT_GE(p.stats.trace.size(), 2u);
  EXPECT_GT(p.stats.counters.at("mcts_improvements"), 1);
}

TEST(LatticeMcts, DeterministicForASeed) {
  Rng gen(8);
  const Instance inst = generateInstance(GeneratorDef{3, 3, 2, 1, 1}, gen);
  const Plan a = run(inst, 42, {"warm_start=false"}), b = run(inst, 42, {"warm_start=false"});
  EXPECT_EQ(a.operations, b.operations);
  EXPECT_EQ(a.stats.counters.at("nodes"), b.stats.counters.at("nodes"));
}

// profile=paper: no warm start, step_iterations rollouts per committed decision, the plan being
// the committed sequence (one offer); stopped before the goal it has none.
TEST(LatticeMcts, PaperProfileCommitsOneDecisionPerStep) {
  Rng gen(12);
  for (int trial = 0; trial < 6; ++trial) {
    const Instance inst = generateInstance(GeneratorDef{1, 10, 2 + trial % 2, 1, trial < 3 ? 1.0 : 1e5}, gen);
    Rng rng(4);
    const Plan p = latticePlanners()
                       .create("mcts", {"profile=paper", "step_iterations=30"})
                       ->solve(inst, Termination::timeLimit(10), rng);
    expectValid(p, inst);
    EXPECT_EQ(p.stats.profile, "paper");
    EXPECT_EQ(p.stats.trace.size(), 1u);
    const double steps = p.stats.counters.at("committed_steps");
    EXPECT_EQ(steps, static_cast<double>(p.cost.operations));
    EXPECT_EQ(p.stats.iterations, static_cast<std::uint64_t>(30 * steps));
    EXPECT_EQ(p.stats.counters.count("mcts_improvements"), 0u);
  }
  const Instance inst = generateInstance(GeneratorDef{1, 12, 2, 1, 1}, gen);
  Rng rng(4);
  const Plan cut = latticePlanners()
                       .create("mcts", {"profile=paper", "step_iterations=30"})
                       ->solve(inst, Termination::iterations(60), rng);
  EXPECT_EQ(cut.status, SolveStatus::kTimedOut);
  EXPECT_TRUE(cut.operations.empty());
}

TEST(LatticeMcts, TravelDominatedCostUsesExtraOperations) {
  // cycle (1 6 2 7): at N* = 5 the arm travels 20; with two buffers and one extra operation
  // (lift at 1 and 2, deliver at 6 and 7, back) only 12
  const Instance inst = make(1, 7, {6, 7, 3, 4, 5, 2, 1}, 2, 1, 1e5);
  ASSERT_EQ(minOperations(inst), 5);
  const Plan p = run(inst, 1, {}, 3000);
  expectValid(p, inst);
  EXPECT_LE(p.cost.distance, 12 + 1e-9);
  EXPECT_GT(p.cost.operations, 5);
}

TEST(LatticeMcts, ReducedActionsPlaceHeldGoalObjects) {
  const Instance inst = make(1, 5, {4, 2, 5, 1, 3}, 2, 1, 1);
  MctsState s(inst);
  std::vector<Operation> acts;
  s.actions(acts);
  // cells 1, 3, 4, 5 are misplaced; cell 2 is not offered
  ASSERT_EQ(acts.size(), 4u);
  for (const Operation& a : acts) EXPECT_NE(a.cell, 2);
  s.apply(Operation{1, 4, kNoObject});  // hold object 4
  s.actions(acts);
  // 1D range: between held goal cells around the arm: [1, 4]; at 4 the held 4 goes home
  for (const Operation& a : acts) {
    EXPECT_LE(a.cell, 4);
    if (a.cell == 4) {
      EXPECT_EQ(a.place, 4);
    }
  }
}

}  // namespace
}  // namespace rearrange::lattice
