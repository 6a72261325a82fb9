// Lattice `opt` (OPT-MBLR): reference vectors, agreement with an exhaustive search written here
// (Dijkstra over raw arrangements, minimising operations then distance), the 1D single-buffer
// closed form, opt <= dp, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <unordered_map>
#include <numeric>
#include <queue>
#include <unordered_set>

#include "rearrange/lattice/cost.h"
#include "rearrange/lattice/generator.h"
#include "rearrange/lattice/io.h"
#include "rearrange/lattice/opt.h"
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

Plan run(const std::string& planner, const Instance& inst) {
  Rng rng(1);
  return latticePlanners().create(planner)->solve(inst, Termination::timeLimit(30), rng);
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

// The fewest operations and, among those, the least distance, by Dijkstra over raw states
// (cell contents and arm cell; the held objects are the ones in no cell) with every legal
// operation: pick, place, or swap at any cell. Knows nothing of cycles. m <= 7.
std::pair<std::int64_t, double> exhaustive(const Instance& inst) {
  const int m = inst.cells(), k = inst.buffers();
  using Key = std::uint64_t;
  const auto encode = [&](const std::vector<int>& content, int arm) {
    Key key = static_cast<Key>(arm);
    for (int c = 1; c <= m; ++c) key |= static_cast<Key>(content[c]) << (3 * c);
    return key;
  };
  const auto decode = [&](Key key, std::vector<int>& content) {
    for (int c = 1; c <= m; ++c) content[c] = static_cast<int>((key >> (3 * c)) & 7);
    return static_cast<int>(key & 7);
  };
  using Cost = std::pair<std::int64_t, double>;
  struct Item {
    Cost cost;
    Key key;
    bool final;
    bool operator<(const Item& o) const { return o.cost < cost; }
  };
  std::vector<int> content(m + 1, 0), goal(m + 1, 0);
  for (int c = 1; c <= m; ++c) content[c] = inst.startObject(c), goal[c] = inst.goalObject(c);
  std::unordered_map<Key, Cost> best;
  std::unordered_set<Key> done;
  std::priority_queue<Item> queue;
  const Key start = encode(content, kRestCell);
  best[start] = {0, 0.0};
  queue.push({{0, 0.0}, start, false});
  while (!queue.empty()) {
    const Item it = queue.top();
    queue.pop();
    if (it.final) return it.cost;
    if (!done.insert(it.key).second) continue;
    const int arm = decode(it.key, content);
    std::vector<char> in_cell(m + 1, 0);
    for (int c = 1; c <= m; ++c) in_cell[content[c]] = 1;
    std::vector<int> held;
    for (int o = 1; o <= m; ++o)
      if (!in_cell[o]) held.push_back(o);
    if (held.empty() && content == goal) {
      queue.push({{it.cost.first, it.cost.second + cellDistance(inst, arm, kRestCell)}, it.key, true});
      continue;
    }
    const auto relax = [&](int c, const std::vector<int>& next) {
      const Key key = encode(next, c);
      const Cost cost{it.cost.first + 1, it.cost.second + cellDistance(inst, arm, c)};
      auto found = best.find(key);
      if (found != best.end() && !(cost < found->second)) return;
      best[key] = cost;
      queue.push({cost, key, false});
    };
    for (int c = 1; c <= m; ++c) {
      std::vector<int> next = content;
      const int x = content[c];
      if (x != 0 && static_cast<int>(held.size()) < k) {
        next[c] = 0;
        relax(c, next);
      }
      for (int y : held) {
        next[c] = y;
        relax(c, next);  // a place into an empty cell or a swap with x
      }
    }
  }
  ADD_FAILURE() << "no plan";
  return {0, 0.0};
}

TEST(LatticeOpt, ReferenceVectors) {
  const std::vector<std::pair<std::vector<int>, std::vector<double>>> vectors = {
      {{4, 2, 5, 1, 3}, {10, 8, 8}},
      {{2, 3, 1, 5, 7, 8, 4, 6}, {16, 14, 14}},
      {{7, 1, 5, 4, 6, 2, 3}, {18, 18, 18}},
      {{3, 9, 4, 1, 7, 6, 2, 5, 8}, {24}},
  };
  for (const auto& [start, d] : vectors)
    for (std::size_t k = 1; k <= d.size(); ++k) {
      const Instance inst = make(1, static_cast<int>(start.size()), start, static_cast<int>(k));
      const Plan p = run("opt", inst);
      expectGoodPlan(p, inst);
      EXPECT_DOUBLE_EQ(p.cost.distance, d[k - 1]) << "k=" << k;
      EXPECT_EQ(p.stats.counters.at("proved_optimal"), 1);
    }
  const std::vector<int> grid = {4, 15, 8, 10, 14, 12, 5, 6, 13, 9, 2, 1, 16, 7, 3, 11};
  for (int k : {1, 2}) {
    const Instance inst = make(4, 4, grid, k);
    const Plan p = run("opt", inst);
    expectGoodPlan(p, inst);
    EXPECT_EQ(p.cost.operations, 18);
    EXPECT_EQ(p.stats.counters.at("proved_optimal"), 1);
    if (k == 2) {
      EXPECT_NEAR(p.cost.distance, 31.311, 5e-4);
    }
    // the single-buffer reference 36.369 is cycle following with splicing, not proven optimal
    if (k == 1) {
      EXPECT_LE(p.cost.distance, 36.369 + 5e-4);
    }
  }
}

TEST(LatticeOpt, EqualsExhaustiveSearchOnTinyInstances) {
  Rng gen(31);
  for (int trial = 0; trial < 36; ++trial) {
    const bool grid = trial % 3 == 2;
    const int m = grid ? 6 : 3 + trial % 4;  // 1 x 3 .. 1 x 6 and 2 x 3
    const int k = 1 + trial % 3;
    const Instance inst =
        generateInstance(grid ? GeneratorDef{2, 3, k, 1, 1} : GeneratorDef{1, m, k, 1, 1}, gen);
    const auto [ops, distance] = exhaustive(inst);
    const Plan p = run("opt", inst);
    expectGoodPlan(p, inst);
    ASSERT_EQ(p.cost.operations, ops) << toText(instanceToJson(inst));
    ASSERT_NEAR(p.cost.distance, distance, 1e-9) << toText(instanceToJson(inst));
    EXPECT_EQ(p.stats.counters.at("proved_optimal"), 1);
  }
}

TEST(LatticeOpt, OneBufferMatchesClosedFormAndBeatsDp) {
  Rng gen(12);
  for (int trial = 0; trial < 30; ++trial) {
    const int m = 4 + trial % 7;
    const int k = 1 + trial % 3;
    const Instance inst = generateInstance(GeneratorDef{1, m, k, 1, 1}, gen);
    const Plan p = run("opt", inst);
    expectGoodPlan(p, inst);
    EXPECT_EQ(p.stats.counters.at("proved_optimal"), 1);
    if (k == 1) {
      EXPECT_DOUBLE_EQ(p.cost.distance, optimalSingleBufferDistance1D(inst));
    }
    EXPECT_LE(p.cost.distance, run("dp", inst).cost.distance + 1e-9);
  }
}

TEST(LatticeOpt, LargeInstancesGetDpPlanUnproved) {
  Rng gen(4);
  const Instance inst = generateInstance(GeneratorDef{6, 6, 2, 1, 1}, gen);
  const Plan p = run("opt", inst);
  expectGoodPlan(p, inst);
  EXPECT_EQ(p.stats.counters.at("proved_optimal"), 0);
  EXPECT_EQ(p.stats.counters.at("search_skipped"), 1);
  EXPECT_DOUBLE_EQ(p.cost.distance, run("dp", inst).cost.distance);
}

TEST(LatticeOpt, Deterministic) {
  Rng gen(9);
  const Instance inst = generateInstance(GeneratorDef{3, 3, 2, 1, 1}, gen);
  EXPECT_EQ(run("opt", inst).operations, run("opt", inst).operations);
}

}  // namespace
}  // namespace rearrange::lattice
