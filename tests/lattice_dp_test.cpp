// Lattice `dp` (DP-MBLR): reference vectors for k = 2 and 3, dp <= single, N = N*, validator
// agreement, the assignment ILP, the merge DP, the memory-budget fallback, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <numeric>

#include "lattice/assignment.h"
#include "rearrange/lattice/cost.h"
#include "rearrange/lattice/dp.h"
#include "lattice/dp_merge.h"
#include "rearrange/lattice/generator.h"
#include "rearrange/lattice/io.h"
#include "rearrange/lattice/planner.h"
#include "rearrange/lattice/structure.h"
#include "rearrange/lattice/validator.h"

namespace rearrange::lattice {
namespace {

Instance make(int rows, int cols, std::vector<int> start, int k) {
  InstanceDef d;
  d.rows = rows;
  d.cols = cols;
  d.buffers = k;
  d.goal.resize(start.size());
  std::iota(d.goal.begin(), d.goal.end(), 1);
  d.start = std::move(start);
  return Instance::create(std::move(d));
}

Plan run(const std::string& planner, const Instance& inst, std::vector<std::string> opts = {}) {
  Rng rng(1);
  return latticePlanners().create(planner, opts)->solve(inst, Termination::timeLimit(10), rng);
}

void expectGoodPlan(const Plan& p, const Instance& inst) {
  ASSERT_EQ(p.status, SolveStatus::kSolved) << p.stats.message;
  const ValidationResult v = validatePlan(inst, p.operations);
  ASSERT_TRUE(v.valid) << p.planner << ": " << v.reason;
  EXPECT_EQ(p.cost.operations, v.cost.operations);
  EXPECT_DOUBLE_EQ(p.cost.distance, v.cost.distance);
  EXPECT_DOUBLE_EQ(p.cost.total, v.cost.total);
  EXPECT_EQ(p.cost.operations, minOperations(inst));
  EXPECT_EQ(p.stats.counters.count("rejected_invalid_plans"), 0u);
  EXPECT_GE(p.cost.distance, lowerBounds(inst).distance_at_min_operations - 1e-9);
}

struct Vector1D {
  std::vector<int> start;
  double d2, d3;
};

TEST(LatticeDp, ReferenceVectors1D) {
  const std::vector<Vector1D> vectors = {
      {{4, 2, 5, 1, 3}, 8, 8},
      {{2, 3, 1, 5, 7, 8, 4, 6}, 14, 14},
      {{7, 1, 5, 4, 6, 2, 3}, 18, 18},
  };
  for (const Vector1D& t : vectors) {
    const int m = static_cast<int>(t.start.size());
    for (int k : {2, 3}) {
      const Instance inst = make(1, m, t.start, k);
      const Plan p = run("dp", inst);
      expectGoodPlan(p, inst);
      EXPECT_DOUBLE_EQ(p.cost.distance, k == 2 ? t.d2 : t.d3) << "k=" << k;
    }
  }
}

TEST(LatticeDp, Reference2DVector) {
  const Instance inst = make(4, 4, {4, 15, 8, 10, 14, 12, 5, 6, 13, 9, 2, 1, 16, 7, 3, 11}, 2);
  const Plan p = run("dp", inst);
  expectGoodPlan(p, inst);
  EXPECT_EQ(p.cost.operations, 18);
  EXPECT_NEAR(p.cost.distance, 31.311, 5e-4);
}

TEST(LatticeDp, NeverWorseThanSingleOnRandom) {
  Rng gen(77);
  int strictly_better = 0, trials = 0;
  for (int trial = 0; trial < 90; ++trial) {
    const bool two_d = trial % 2 == 1;
    const int m = 4 + static_cast<int>(uniformIndex(gen, 36));
    const int side = static_cast<int>(std::ceil(std::sqrt(m)));
    const int k = 2 + trial % 3;
    const Instance inst = generateInstance(
        two_d ? GeneratorDef{side, side, k, 1, 1} : GeneratorDef{1, m, k, 1, 1}, gen);
    const Plan single = run("single", inst);
    const Plan dp = run("dp", inst);
    expectGoodPlan(dp, inst);
    ASSERT_LE(dp.cost.distance, single.cost.distance + 1e-9) << toText(instanceToJson(inst));
    strictly_better += dp.cost.distance < single.cost.distance - 1e-9;
    ++trials;
  }
  // the merge must actually use the buffers, not only fall back to the single-buffer plan
  EXPECT_GT(strictly_better, trials / 2);
}

TEST(LatticeDp, OneBufferEqualsSingle) {
  Rng gen(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Instance inst = generateInstance(GeneratorDef{1 + trial % 2 * 4, 12, 1, 1, 1}, gen);
    EXPECT_DOUBLE_EQ(run("dp", inst).cost.distance, run("single", inst).cost.distance);
  }
}

TEST(LatticeDp, Deterministic) {
  Rng gen(11);
  const Instance inst = generateInstance(GeneratorDef{6, 6, 3, 1, 1}, gen);
  const Plan a = run("dp", inst), b = run("dp", inst);
  EXPECT_EQ(a.operations, b.operations);
}

TEST(LatticeDp, MemoryBudgetFallsBackToFewerBuffers) {
  Rng gen(8);
  const Instance inst = generateInstance(GeneratorDef{1, 120, 3, 1, 1}, gen);
  // 0 MiB: no table fits, so dp ends with the single-buffer plan and says so
  const Plan p = run("dp", inst, {"memory_budget_mb=0"});
  expectGoodPlan(p, inst);
  EXPECT_EQ(p.stats.counters.at("buffers_merged"), 1);
  EXPECT_EQ(p.stats.counters.at("memory_fallback"), 1);
  EXPECT_DOUBLE_EQ(p.cost.distance, optimalSingleBufferDistance1D(inst));
  const Plan full = run("dp", inst);
  EXPECT_EQ(full.stats.counters.at("memory_fallback"), 0);
  EXPECT_LE(full.cost.distance, p.cost.distance);
}

// profile=paper: the merged plan of Algorithm 1 only, no entry refinement and no sweep or
// single-buffer plan offered first; the default's refinement and fallbacks never make it worse.
TEST(LatticeDp, PaperProfileOffersTheMergeAlone) {
  Rng gen(17);
  int refinement_helped = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const Instance inst = generateInstance(GeneratorDef{1, 30, 2 + trial % 2, 1, 1}, gen);
    const Plan paper = run("dp", inst, {"profile=paper"}), improved = run("dp", inst);
    expectGoodPlan(paper, inst);
    expectGoodPlan(improved, inst);
    EXPECT_EQ(paper.stats.trace.size(), 1u);
    EXPECT_EQ(paper.stats.counters.at("refine_rows_used"), 0);
    EXPECT_DOUBLE_EQ(paper.cost.distance, paper.stats.counters.at("merge_distance"));
    EXPECT_EQ(paper.stats.counters.count("single_distance"), 0u);
    EXPECT_LE(improved.cost.distance, paper.cost.distance + 1e-9);
    refinement_helped += improved.cost.distance < paper.cost.distance - 1e-9 ? 1 : 0;
  }
  EXPECT_GT(refinement_helped, 0);
}

TEST(LatticeDp, BadOptionsAreInvalidInput) {
  const Instance inst = make(1, 5, {4, 2, 5, 1, 3}, 2);
  EXPECT_EQ(run("dp", inst, {"memory_budget_mb=-1"}).status, SolveStatus::kInvalidInput);
  EXPECT_EQ(run("dp", inst, {"ilp_time_limit=0"}).status, SolveStatus::kInvalidInput);
}

TEST(LatticeAssignment, PaperExampleAndBruteForce) {
  // Sec. V-A.1: cycles of 10, 5, 5, 2 objects (work 11, 6, 6, 3) on two buffers: min 12
  const BottleneckAssignment a = assignBottleneck({11, 6, 6, 3}, 2);
  EXPECT_EQ(a.min_load, 12);
  EXPECT_TRUE(a.proved_optimal);
  EXPECT_EQ(a.bin[0], a.bin[3]);
  EXPECT_EQ(a.bin[1], a.bin[2]);
  Rng gen(5);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + static_cast<int>(uniformIndex(gen, 8));
    const int bins = 2 + static_cast<int>(uniformIndex(gen, 3));
    std::vector<std::int64_t> w(n);
    for (auto& x : w) x = 3 + static_cast<std::int64_t>(uniformIndex(gen, 30));
    // brute force over bins^n labelings
    std::int64_t best = 0;
    std::vector<int> lab(n, 0);
    for (;;) {
      std::vector<std::int64_t> load(bins, 0);
      for (int i = 0; i < n; ++i) load[lab[i]] += w[i];
      best = std::max(best, *std::min_element(load.begin(), load.end()));
      int i = 0;
      while (i < n && ++lab[i] == bins) lab[i++] = 0;
      if (i == n) break;
    }
    const BottleneckAssignment got = assignBottleneck(w, bins);
    EXPECT_EQ(got.min_load, best) << "trial " << trial;
    EXPECT_TRUE(std::is_sorted(got.load.rbegin(), got.load.rend()));
    std::vector<std::int64_t> load(bins, 0);
    for (int i = 0; i < n; ++i) load[got.bin[i]] += w[i];
    EXPECT_EQ(load, got.load);
  }
}

TEST(LatticeDpMerge, MergeIsOptimalInterleavingOfTwoSequences) {
  // brute force over all interleavings of two short sequences on a 3 x 4 lattice
  const Instance inst = make(3, 4, {2, 1, 4, 3, 6, 5, 8, 7, 10, 9, 12, 11}, 2);
  const std::vector<Operation> a = {{1, 2, 0}, {2, 1, 2}, {1, 0, 1}};
  const std::vector<Operation> b = {{12, 11, 0}, {11, 12, 11}, {12, 0, 12}, {5, 6, 0}};
  const auto merged = mergeTaskSequences(inst, {a, b}, std::size_t{1} << 20);
  ASSERT_TRUE(merged);
  double best = 1e18;
  for (unsigned mask = 0; mask < (1u << 7); ++mask) {
    if (__builtin_popcount(mask) != 3) continue;
    std::vector<Operation> ops;
    std::size_t i = 0, j = 0;
    for (int s = 0; s < 7; ++s) ops.push_back((mask >> s) & 1 ? a[i++] : b[j++]);
    best = std::min(best, planDistance(inst, ops));
  }
  EXPECT_NEAR(planDistance(inst, *merged), best, 1e-9);
  EXPECT_EQ(merged->size(), 7u);
  EXPECT_FALSE(mergeTaskSequences(inst, {a, b}, 10));  // over the budget
}

// a merge of more rows than stepping_stone_rows is preceded by the plan of one buffer fewer; the
// run keeps the better of the two, and without the stepping stone it is the three-buffer merge
TEST(LatticeDp, LongMergeIsPrecededByThePlanOfOneBufferFewer) {
  Rng gen(8);
  const Instance inst = generateInstance(GeneratorDef{1, 120, 3, 1, 1}, gen);
  const Plan stepped = run("dp", inst, {"stepping_stone_rows=1000"});
  const Plan plain = run("dp", inst);
  Json two_buffers = instanceToJson(inst);
  two_buffers["buffers"] = 2;
  const Plan two = run("dp", instanceFromJson(two_buffers));
  expectGoodPlan(stepped, inst);
  EXPECT_EQ(stepped.stats.counters.at("stepping_stone_buffers"), 2);
  EXPECT_EQ(plain.stats.counters.count("stepping_stone_buffers"), 0u);
  EXPECT_EQ(stepped.stats.counters.at("buffers_merged"), 3);
  EXPECT_DOUBLE_EQ(stepped.cost.distance, std::min(plain.cost.distance, two.cost.distance));
  EXPECT_EQ(run("dp", inst, {"stepping_stone_rows=-1"}).status, SolveStatus::kInvalidInput);
}

// least distance over every interleaving of the sequences, by enumeration
double bruteForceMergeDistance(const Instance& inst, const std::vector<std::vector<Operation>>& seqs) {
  std::vector<std::size_t> at(seqs.size(), 0);
  std::vector<Operation> ops;
  double best = std::numeric_limits<double>::infinity();
  const std::function<void()> extend = [&] {
    bool done = true;
    for (std::size_t j = 0; j < seqs.size(); ++j) {
      if (at[j] == seqs[j].size()) continue;
      done = false;
      ops.push_back(seqs[j][at[j]++]);
      extend();
      --at[j];
      ops.pop_back();
    }
    if (done) best = std::min(best, planDistance(inst, ops));
  };
  extend();
  return best;
}

// the merge with its cost window and packed back pointers is the exact DP: on seeded 1D and 2D
// instances with 2-5 buffers (1, 2 and 4 bits per back pointer) its interleaving is as short as
// the best of all interleavings, and it is a permutation of the tasks keeping each sequence's order
TEST(LatticeDpMerge, MatchesBruteForceOnSeededInstances) {
  Rng gen(2026);
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int k = 2 + trial % 4;
    const GeneratorDef def = trial % 3 == 0 ? GeneratorDef{3, 4, k, 1, 1} : GeneratorDef{1, 11, k, 1, 1};
    const Instance inst = generateInstance(def, gen);
    const auto seqs = dpBufferSequences(inst, k, 1.0);
    std::size_t ops = 0, nonempty = 0;
    for (const auto& q : seqs) ops += q.size(), nonempty += !q.empty();
    if (nonempty < 2 || ops > 13) continue;  // nothing to interleave, or too many to enumerate
    const auto merged = mergeTaskSequences(inst, seqs, std::size_t{1} << 20);
    ASSERT_TRUE(merged);
    ASSERT_EQ(merged->size(), ops);
    for (const auto& q : seqs) {  // each sequence's tasks appear in its order
      std::size_t next = 0;
      for (const Operation& op : *merged)
        if (next < q.size() && op == q[next]) ++next;
      EXPECT_EQ(next, q.size());
    }
    EXPECT_DOUBLE_EQ(planDistance(inst, *merged), bruteForceMergeDistance(inst, seqs)) << "trial " << trial;
    ++compared;
  }
  EXPECT_GE(compared, 30);
}

// 1D m = 300 with three buffers: a full table of a cost and a buffer index per entry (the merge
// before the ring of cost rows and packed back pointers) takes over 20 MiB, more than a 2 MiB
// budget, where dp used to fall back to two buffers; the merge now fits and makes the plan of
// the default budget
TEST(LatticeDp, ThreeBuffersFitWhereTheFullTableDidNot) {
  Rng gen(8);
  const Instance inst = generateInstance(GeneratorDef{1, 300, 3, 1, 1}, gen);
  const auto seqs = dpBufferSequences(inst, 3, 1.0);
  const std::size_t full_table = mergeTableRows(seqs) * 3 * (sizeof(double) + sizeof(std::uint16_t));
  ASSERT_GT(full_table, std::size_t{20} << 20);
  EXPECT_LE(mergeTableBytes(seqs), std::size_t{2} << 20);
  const Plan p = run("dp", inst, {"memory_budget_mb=2"});
  expectGoodPlan(p, inst);
  EXPECT_EQ(p.stats.counters.at("buffers_merged"), 3);
  EXPECT_EQ(p.stats.counters.at("memory_fallback"), 0);
  EXPECT_EQ(p.stats.counters.at("merge_table_bytes"), static_cast<double>(mergeTableBytes(seqs)));
  EXPECT_EQ(p.operations, run("dp", inst).operations);
}

}  // namespace
}  // namespace rearrange::lattice
