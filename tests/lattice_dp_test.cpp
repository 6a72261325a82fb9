// Lattice `dp` (DP-MBLR): reference vectors for k = 2 and 3, dp <= single, N = N*, validator
// agreement, the assignment ILP, the merge DP (against brute force, and the packed table against
// a dense one), the memory-budget fallback, determinism.
#include <gtest/gtest.h>

#include <algorithm>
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

// Trial t: 1D for even t, 2D (ceil(sqrt m)^2 cells) for odd t, m in 4 .. 3 + spread,
// k = 2 + t % 3.
Instance randomInstance(Rng& gen, int trial, int spread) {
  const bool two_d = trial % 2 == 1;
  const int m = 4 + static_cast<int>(uniformIndex(gen, spread));
  const int side = static_cast<int>(std::ceil(std::sqrt(m)));
  const int k = 2 + trial % 3;
  return generateInstance(two_d ? GeneratorDef{side, side, k, 1, 1} : GeneratorDef{1, m, k, 1, 1}, gen);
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
    const Instance inst = randomInstance(gen, trial, 36);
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

// The dense merge table, every (T, f) with its cost and link, filled forwards: from each row in
// increasing order, each finished state pushes to its successors. Same recurrence and the same
// tie-breaking as mergeTaskSequences (lowest buffer index), so the plans must be identical.
std::vector<Operation> denseMerge(const Instance& inst, const std::vector<std::vector<Operation>>& all) {
  std::vector<std::vector<Operation>> s;
  for (const auto& q : all)
    if (!q.empty()) s.push_back(q);
  const std::size_t k = s.size();
  if (k == 0) return {};
  std::vector<std::size_t> radix(k), t(k, 0);
  std::size_t rows = 1;
  for (std::size_t j = 0; j < k; ++j) radix[j] = rows, rows *= s[j].size() + 1;
  std::vector<double> cost(rows * k, 1e300);
  std::vector<int> link(rows * k, -1);  // -1: from rest
  const auto cell = [&](std::size_t j, std::size_t done) { return s[j][done - 1].cell; };
  for (std::size_t j = 0; j < k; ++j) cost[radix[j] * k + j] = cellDistance(inst, kRestCell, cell(j, 1));
  for (std::size_t row = 0; row < rows; ++row) {
    for (std::size_t j = 0, r = row; j < k; ++j) t[j] = r % (s[j].size() + 1), r /= s[j].size() + 1;
    for (std::size_t g = 0; g < k; ++g) {
      if (t[g] == 0) continue;
      for (std::size_t f = 0; f < k; ++f) {
        if (t[f] == s[f].size()) continue;
        const std::size_t to = (row + radix[f]) * k + f;
        const double c = cost[row * k + g] + cellDistance(inst, cell(g, t[g]), cell(f, t[f] + 1));
        if (c < cost[to]) cost[to] = c, link[to] = static_cast<int>(g);
      }
    }
  }
  std::size_t f = 0;
  double best = 1e300;
  for (std::size_t j = 0; j < k; ++j) {
    const double c = cost[(rows - 1) * k + j] + cellDistance(inst, cell(j, s[j].size()), kRestCell);
    if (c < best) best = c, f = j;
  }
  std::vector<Operation> out;
  std::vector<std::size_t> at(k);
  for (std::size_t j = 0; j < k; ++j) at[j] = s[j].size();
  for (std::size_t row = rows - 1;;) {
    out.push_back(s[f][at[f] - 1]);
    const int g = link[row * k + f];
    row -= radix[f];
    --at[f];
    if (g < 0) break;
    f = static_cast<std::size_t>(g);
  }
  std::reverse(out.begin(), out.end());
  return out;
}

TEST(LatticeDpMerge, PackedTableEqualsDenseTable) {
  Rng gen(2024);
  int compared = 0;
  // DP-MBLR's own per-buffer sequences on random 1D and 2D instances, k = 2-4
  for (int trial = 0; trial < 120; ++trial) {
    const Instance inst = randomInstance(gen, trial, 40);
    const auto seqs = dpBufferSequences(inst, inst.buffers(), 1.0);
    const auto packed = mergeTaskSequences(inst, seqs, std::size_t{1} << 30);
    ASSERT_TRUE(packed);
    const std::vector<Operation> dense = denseMerge(inst, seqs);
    ASSERT_EQ(*packed, dense) << toText(instanceToJson(inst));
    EXPECT_EQ(planDistance(inst, *packed), planDistance(inst, dense));
    ++compared;
  }
  // arbitrary cells (ties in 2D distances, repeated cells, empty and one-task sequences),
  // k = 2-6: links 1, 2 and 3 bits wide, a row at a time (k <= 4) and one by one (k = 5, 6,
  // where 3-bit links straddle 64-bit words)
  const Instance grid = make(5, 5, [] {
    std::vector<int> v(25);
    std::iota(v.begin(), v.end(), 1);
    return v;
  }(), 6);
  for (int trial = 0; trial < 200; ++trial) {
    const int k = 2 + trial % 5;
    std::vector<std::vector<Operation>> seqs(k);
    for (auto& q : seqs) {
      const int n = static_cast<int>(uniformIndex(gen, trial % 7 == 0 ? 2 : 7));
      for (int i = 0; i < n; ++i) q.push_back({1 + static_cast<int>(uniformIndex(gen, 25)), 0, 0});
    }
    const auto packed = mergeTaskSequences(grid, seqs, std::size_t{1} << 30);
    ASSERT_TRUE(packed);
    ASSERT_EQ(*packed, denseMerge(grid, seqs)) << "trial " << trial;
    ++compared;
  }
  EXPECT_EQ(compared, 320);
}

TEST(LatticeDpMerge, ThreeBuffersAtOneThousandCellsFitTheBudget) {
  // k = 3 at 1D m = 1000: three equal sequences of 336 (a random instance's N* is m + H_m - 2
  // on average), where a dense table of costs and links would need 1.1 GiB; and the worst any
  // permutation can do, N* = 3m / 2 (all 2-cycles) in three sequences of 500
  const std::size_t budget = std::size_t{512} << 20;
  const std::vector<Operation> third(336), worst(500);
  EXPECT_EQ(mergeTableRows({third, third, third}), std::size_t{337} * 337 * 337);
  EXPECT_LT(mergeTableBytes({third, third, third}), std::size_t{32} << 20);
  EXPECT_LT(mergeTableBytes({worst, worst, worst}), std::size_t{100} << 20);
  // and four buffers at m = 1000 still exceed it, so the fallback stays for larger k
  const std::vector<Operation> big(625), rest(128);
  EXPECT_GT(mergeTableBytes({big, rest, rest, rest}), budget);
  EXPECT_EQ(mergeTableBytes({third}), 0u);
  EXPECT_EQ(mergeTableBytes({third, {}}), 0u);
}

TEST(LatticeDp, ThreeBuffersMergedWhereADenseTableWouldNotFit) {
  // m = 200, k = 3 in 1 MiB: a dense table of costs (30 bytes a row) would need several MiB
  Rng gen(9);
  const Instance inst = generateInstance(GeneratorDef{1, 200, 3, 1, 1}, gen);
  const auto seqs = dpBufferSequences(inst, 3, 1.0);
  ASSERT_GT(mergeTableRows(seqs) * 30, std::size_t{1} << 20);
  const Plan p = run("dp", inst, {"memory_budget_mb=1"});
  expectGoodPlan(p, inst);
  EXPECT_EQ(p.stats.counters.at("buffers_merged"), 3);
  EXPECT_EQ(p.stats.counters.at("memory_fallback"), 0);
  EXPECT_LE(p.stats.counters.at("merge_table_bytes"), double(std::size_t{1} << 20));
}

}  // namespace
}  // namespace rearrange::lattice
