// Lattice planners `single` and `sweep`: reference vectors, the 1D closed form, validator
// agreement over every registered planner, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "rearrange/lattice/cost.h"
#include "rearrange/lattice/cycle_following.h"
#include "rearrange/lattice/generator.h"
#include "rearrange/lattice/io.h"
#include "rearrange/lattice/planner.h"
#include "rearrange/lattice/structure.h"
#include "rearrange/lattice/validator.h"

namespace rearrange::lattice {
namespace {

Instance make(int rows, int cols, std::vector<int> start, int k = 1) {
  InstanceDef d;
  d.rows = rows;
  d.cols = cols;
  d.buffers = k;
  d.goal.resize(start.size());
  std::iota(d.goal.begin(), d.goal.end(), 1);
  d.start = std::move(start);
  return Instance::create(std::move(d));
}

Instance line(std::vector<int> start, int k = 1) {
  const int m = static_cast<int>(start.size());
  return make(1, m, std::move(start), k);
}

Plan run(const std::string& planner, const Instance& inst, std::uint64_t seed = 1) {
  Rng rng(seed);
  return latticePlanners().create(planner)->solve(inst, Termination::timeLimit(10), rng);
}

// Solved, valid, cost equal to the validator's, N = N*, no rejected offers.
void expectGoodPlan(const Plan& p, const Instance& inst) {
  ASSERT_EQ(p.status, SolveStatus::kSolved) << p.stats.message;
  const ValidationResult v = validatePlan(inst, p.operations);
  ASSERT_TRUE(v.valid) << p.planner << ": " << v.reason;
  EXPECT_EQ(p.cost.operations, v.cost.operations);
  EXPECT_DOUBLE_EQ(p.cost.distance, v.cost.distance);
  EXPECT_DOUBLE_EQ(p.cost.total, v.cost.total);
  EXPECT_EQ(p.cost.operations, minOperations(inst));
  EXPECT_EQ(p.stats.counters.count("rejected_invalid_plans"), 0u);
  EXPECT_GE(p.cost.total, p.stats.lower_bound - 1e-9);
  EXPECT_GE(p.cost.distance, lowerBounds(inst).distance_at_min_operations - 1e-9);
}

TEST(LatticePlanners, RegistryListsSingleAndSweep) {
  const auto names = latticePlanners().names();
  EXPECT_NE(std::find(names.begin(), names.end(), "single"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "sweep"), names.end());
}

struct Vector1D {
  std::vector<int> start;
  std::int64_t n_star;
  double d1;
  double sweep;  // -1: not given by the reference
};

TEST(LatticePlanners, ReferenceVectors1D) {
  const std::vector<Vector1D> vectors = {
      {{4, 2, 5, 1, 3}, 6, 10, 14},
      {{2, 3, 1, 5, 7, 8, 4, 6}, 11, 16, -1},
      {{3, 9, 4, 1, 7, 6, 2, 5, 8}, 10, 24, 26},
      {{7, 1, 5, 4, 6, 2, 3}, 7, 18, -1},
  };
  for (const Vector1D& t : vectors)
    for (int k : {1, 2, 3}) {
      const Instance inst = line(t.start, k);
      const Plan single = run("single", inst);
      expectGoodPlan(single, inst);
      EXPECT_EQ(single.cost.operations, t.n_star);
      EXPECT_DOUBLE_EQ(single.cost.distance, t.d1);
      const Plan sweep = run("sweep", inst);
      expectGoodPlan(sweep, inst);
      EXPECT_DOUBLE_EQ(sweep.cost.distance, sweepDistance1D(inst));
      if (t.sweep >= 0) {
        EXPECT_DOUBLE_EQ(sweep.cost.distance, t.sweep);
      }
    }
}

TEST(LatticePlanners, Reference2DVector) {
  const Instance inst = make(4, 4, {4, 15, 8, 10, 14, 12, 5, 6, 13, 9, 2, 1, 16, 7, 3, 11});
  const Plan p = run("single", inst);
  expectGoodPlan(p, inst);
  EXPECT_EQ(p.cost.operations, 18);
  EXPECT_NEAR(p.cost.distance, 36.369, 5e-4);
  const Plan s = run("sweep", inst);
  expectGoodPlan(s, inst);
  EXPECT_GE(s.cost.distance, p.cost.distance);
}

TEST(LatticePlanners, SingleEqualsClosedFormOnRandom1D) {
  Rng gen(2024);
  for (int trial = 0; trial < 300; ++trial) {
    const int m = 2 + static_cast<int>(uniformIndex(gen, 60));
    const bool column = trial % 5 == 0;  // m x 1 is one-dimensional too
    const Instance inst = generateInstance(GeneratorDef{column ? m : 1, column ? 1 : m, 1, 1, 1}, gen);
    const Plan p = run("single", inst);
    expectGoodPlan(p, inst);
    ASSERT_DOUBLE_EQ(p.cost.distance, optimalSingleBufferDistance1D(inst)) << toText(instanceToJson(inst));
    const Plan s = run("sweep", inst);
    expectGoodPlan(s, inst);
    ASSERT_DOUBLE_EQ(s.cost.distance, sweepDistance1D(inst));
  }
}

TEST(LatticePlanners, SingleOnLarge1DIsFastAndExact) {
  Rng gen(5);
  const Instance inst = generateInstance(GeneratorDef{1, 20000, 1, 1, 1}, gen);
  const Plan p = run("single", inst);
  expectGoodPlan(p, inst);
  EXPECT_DOUBLE_EQ(p.cost.distance, optimalSingleBufferDistance1D(inst));
  EXPECT_LT(p.stats.planning_time_s, 1.0);
}

TEST(LatticePlanners, EveryPlannerValidOn2DAndMixedInstances) {
  Rng gen(99);
  for (int trial = 0; trial < 60; ++trial) {
    const int r = 2 + static_cast<int>(uniformIndex(gen, 6)), c = 2 + static_cast<int>(uniformIndex(gen, 6));
    const Instance inst = generateInstance(GeneratorDef{r, c, 1 + trial % 3, 1, 1}, gen);
    double sweep_distance = 0, single_distance = 0;
    for (const std::string& name : latticePlanners().names()) {
      const Plan p = run(name, inst);
      if (name == "mcts") {
        // minimises c_p N + c_t D, so it may rightly spend operations beyond N* on less travel
        ASSERT_EQ(p.status, SolveStatus::kSolved) << p.stats.message;
        const ValidationResult v = validatePlan(inst, p.operations);
        ASSERT_TRUE(v.valid) << v.reason;
        EXPECT_DOUBLE_EQ(p.cost.total, v.cost.total);
        EXPECT_GE(p.cost.total, p.stats.lower_bound - 1e-9);
        continue;
      }
      expectGoodPlan(p, inst);
      if (name == "sweep") sweep_distance = p.cost.distance;
      if (name == "single") single_distance = p.cost.distance;
    }
    // single offers the sweep plan first and keeps the better one
    EXPECT_LE(single_distance, sweep_distance + 1e-9);
  }
}

TEST(LatticePlanners, ManyCyclesUseTheGreedyFallback) {
  // all 2-cycles: more cycles than the arborescence handles
  const int m = 2 * (kMaxArborescenceCycles + 10);
  std::vector<int> start(m);
  for (int i = 0; i < m; i += 2) start[i] = i + 2, start[i + 1] = i + 1;
  const Instance inst = make(2, m / 2, start);
  ASSERT_GT(static_cast<int>(nonTrivialCycles(inst).size()), kMaxArborescenceCycles);
  expectGoodPlan(run("single", inst), inst);
}

TEST(LatticePlanners, SortedInstanceGivesEmptyPlan) {
  const Instance inst = make(3, 3, {1, 2, 3, 4, 5, 6, 7, 8, 9});
  for (const std::string& name : latticePlanners().names()) {
    const Plan p = run(name, inst);
    EXPECT_EQ(p.status, SolveStatus::kSolved);
    EXPECT_TRUE(p.operations.empty());
    EXPECT_DOUBLE_EQ(p.cost.total, 0);
  }
}

TEST(LatticePlanners, DeterministicForTheSameSeed) {
  Rng gen(3);
  const Instance inst = generateInstance(GeneratorDef{6, 6, 2, 1, 1}, gen);
  for (const std::string& name : latticePlanners().names()) {
    Plan a = run(name, inst, 11), b = run(name, inst, 11);
    EXPECT_EQ(a.operations, b.operations);
    // everything but the timings is byte-identical
    for (Plan* p : {&a, &b}) {
      p->stats.planning_time_s = p->stats.time_to_first_s = p->stats.time_to_best_s = 0;
      for (auto& t : p->stats.trace) t.seconds = 0;
    }
    EXPECT_EQ(toText(planToJson(a)), toText(planToJson(b)));
  }
}

TEST(LatticePlanners, IterationBudgetStillGivesAPlan) {
  Rng gen(4);
  const Instance inst = generateInstance(GeneratorDef{5, 5, 1, 1, 1}, gen);
  Rng rng(1);
  const Plan p = latticePlanners().create("single")->solve(inst, Termination::iterations(1), rng);
  expectGoodPlan(p, inst);
}

// ---- splice machinery ----

TEST(LatticeSplicing, ArborescenceMatchesBruteForceOnSmallGraphs) {
  Rng rng(17);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + static_cast<int>(uniformIndex(rng, 4));  // up to 5 nodes, root 0
    std::vector<std::vector<double>> w(n, std::vector<double>(n));
    for (auto& row : w)
      for (double& x : row) x = static_cast<double>(uniformIndex(rng, 10));
    const std::vector<int> parent = minimumArborescence(w, 0);
    double got = 0;
    for (int v = 1; v < n; ++v) got += w[parent[v]][v];
    // brute force over all parent assignments that form a tree rooted at 0
    double best = 1e18;
    std::vector<int> p(n, 0);
    const std::function<void(int)> rec = [&](int v) {
      if (v == n) {
        for (int x = 1; x < n; ++x) {
          int y = x, steps = 0;
          while (y != 0 && steps <= n) y = p[y], ++steps;
          if (y != 0) return;
        }
        double s = 0;
        for (int x = 1; x < n; ++x) s += w[p[x]][x];
        best = std::min(best, s);
        return;
      }
      for (int u = 0; u < n; ++u)
        if (u != v) p[v] = u, rec(v + 1);
    };
    rec(1);
    EXPECT_DOUBLE_EQ(got, best);
    // the result is a tree
    for (int x = 1; x < n; ++x) {
      int y = x, steps = 0;
      while (y != 0 && steps <= n) y = parent[y], ++steps;
      EXPECT_EQ(y, 0);
    }
  }
}

TEST(LatticeSplicing, MalformedTreesAreRejected) {
  const Instance inst = line({2, 1, 4, 3});
  const auto cycles = nonTrivialCycles(inst);
  SpliceTree t = sweepTree(cycles);
  t.root_order.pop_back();
  EXPECT_THROW(emitSpliceTree(inst, cycles, t), std::invalid_argument);
  t = sweepTree(cycles);
  t.nodes[1].parent = 1;
  EXPECT_THROW(emitSpliceTree(inst, cycles, t), std::invalid_argument);
}

}  // namespace
}  // namespace rearrange::lattice
