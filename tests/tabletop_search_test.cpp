// STRAP, ORLA* and MCTS against an exhaustive reference written here, the lower bound, the
// validator and TRLB; anytime traces, determinism, budgets and the 50 ms termination promise.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/dependency_graph.h"
#include "rearrange/common/input_error.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/strap.h"
#include "rearrange/tabletop/validator.h"
#include "support/tabletop_scenes.h"

namespace rearrange::tabletop {
namespace {

using testing::randomInstance;
using testing::runPlanner;

// Every property a finished plan must have: valid, the validator's cost, at least the lower
// bound, a trace that never increases and ends at the plan's cost.
void expectSound(const Instance& inst, const Plan& p, const std::string& what) {
  ASSERT_EQ(p.status, SolveStatus::kSolved) << what << ": " << p.stats.message;
  const ValidationResult v = validatePlan(inst, p.actions);
  ASSERT_TRUE(v.valid) << what << ": " << v.reason;
  EXPECT_DOUBLE_EQ(v.cost.total, p.cost.total) << what;
  EXPECT_GE(p.cost.total, lowerBound(inst) * (1 - 1e-12)) << what;
  ASSERT_FALSE(p.stats.trace.empty()) << what;
  for (std::size_t i = 1; i < p.stats.trace.size(); ++i) {
    EXPECT_LT(p.stats.trace[i].cost, p.stats.trace[i - 1].cost) << what;
    EXPECT_GE(p.stats.trace[i].seconds, p.stats.trace[i - 1].seconds) << what;
  }
  EXPECT_DOUBLE_EQ(p.stats.trace.back().cost, p.cost.total) << what;
  EXPECT_EQ(p.stats.counters.count("rejected_invalid_plans"), 0u) << what;
}

// ---- exhaustive reference: STRAP's action model over a finite buffer candidate set ----------
// Depth-first branch and bound over every action sequence of at most max_depth moves: an
// object not at its goal and not moved last goes to its goal when free, else to each candidate
// that is on the table, free now and, for an object already in a buffer, overlapping the
// arrangement it left for that buffer. No duplicate detection; pruning only by g + h >= best
// with STRAP's admissible h, so the result is the optimum of the model.
struct Exhaustive {
  Exhaustive(const Instance& i, const std::vector<Vec2>& c, int depth)
      : inst(i), candidates(c), max_depth(depth), tc(i) {}
  const Instance& inst;
  const std::vector<Vec2>& candidates;
  int max_depth;
  TravelModel tc;
  double best = std::numeric_limits<double>::infinity();
  std::vector<Arrangement> history;  // arrangement before each move of the current sequence
  std::vector<int> moved;            // object of each move

  bool collides(const Arrangement& a, int k, const Vec2& p) const {
    for (std::size_t j = 0; j < a.size(); ++j)
      if (static_cast<int>(j) != k && disksCollide(p, inst.radius(k), a[j], inst.radius(j))) return true;
    return false;
  }
  void search(Arrangement& a, const Vec2& robot, double g, int last) {
    const double h = lowerBound(inst, a);
    if (h == 0) {
      best = std::min(best, g);
      return;
    }
    if (g + h >= best || static_cast<int>(moved.size()) >= max_depth) return;
    for (std::size_t kk = 0; kk < a.size(); ++kk) {
      const int k = static_cast<int>(kk);
      const Vec2& goal = inst.disk(k).goal;
      if (k == last || samePose(a[k], goal)) continue;
      auto move = [&](const Vec2& to) {
        const Vec2 from = a[k];
        history.push_back(a);
        moved.push_back(k);
        a[k] = to;
        search(a, to, g + inst.manipulationCost() + tc(robot, from) + tc(from, to), k);
        a[k] = from;
        history.pop_back();
        moved.pop_back();
      };
      if (!collides(a, k, goal)) {
        move(goal);
        continue;
      }
      int t = -1;  // the move into the current buffer
      for (int i = static_cast<int>(moved.size()) - 1; i >= 0 && t < 0; --i)
        if (moved[i] == k) t = i;
      for (const Vec2& c : candidates) {
        if (!diskOnTable(inst.table(), c, inst.radius(k)) || samePose(c, a[k])) continue;
        if (t >= 0 && !collides(history[t], k, c)) continue;
        if (collides(a, k, c)) continue;
        move(c);
      }
    }
  }
  double solve() {
    Arrangement a = inst.startArrangement();
    search(a, inst.robot().start, 0, -1);
    return best;
  }
};

std::vector<Vec2> gridCandidates(int per_side) {
  std::vector<Vec2> out;
  for (int i = 0; i < per_side; ++i)
    for (int j = 0; j < per_side; ++j)
      out.emplace_back((i + 0.5) / per_side, (j + 0.5) / per_side);
  return out;
}

bool hasDependencies(const Instance& inst) {
  const DependencyGraph g = buildDependencyGraph(inst);
  for (int k : g.objects)
    if (!g.successors[k].empty()) return true;
  return false;
}

TEST(SearchTest, StrapAStarMatchesExhaustiveSearchOverFixedBuffers) {
  const std::vector<Vec2> candidates = gridCandidates(3);
  int compared = 0, with_buffers = 0;
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile}) {
    for (int n = 3; n <= 5; ++n) {
      for (std::uint64_t seed = 1; seed <= (n < 5 ? 4u : 2u); ++seed) {
        const Instance inst = randomInstance(n, 0.3, robot, 100 * n + seed);
        Exhaustive ex(inst, candidates, 2 * n + 2);
        const double reference = ex.solve();
        if (!std::isfinite(reference)) continue;
        StrapParams p;
        p.goal_attempt = false;
        p.refine = false;
        p.candidate_buffers = candidates;
        Rng rng(seed);
        const Plan plan = makeStrapPlanner(p)->solve(inst, Termination::iterations(2000000), rng);
        expectSound(inst, plan, "strap n=" + std::to_string(n));
        EXPECT_NEAR(plan.cost.total, reference, 1e-9 * reference) << "n=" << n << " seed=" << seed;
        ++compared;
        if (static_cast<int>(plan.actions.size()) > n) ++with_buffers;
      }
    }
  }
  EXPECT_GE(compared, 12);
  EXPECT_GE(with_buffers, 3);  // the comparison exercises buffers, not only goal orders
}

TEST(SearchTest, GoalAttemptsAndRefinementOnlyLowerStrapsCost) {
  const std::vector<Vec2> candidates = gridCandidates(3);
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const Instance inst = randomInstance(4, 0.3, seed % 2 ? RobotType::kStationary : RobotType::kMobile, 700 + seed);
    Exhaustive ex(inst, candidates, 10);
    const double reference = ex.solve();
    if (!std::isfinite(reference)) continue;
    StrapParams p;
    p.candidate_buffers = candidates;
    Rng rng(seed);
    const Plan plan = makeStrapPlanner(p)->solve(inst, Termination::iterations(2000000), rng);
    expectSound(inst, plan, "strap");
    EXPECT_LE(plan.cost.total, reference * (1 + 1e-9));
  }
}

// Without dependencies every planner here moves objects straight to their goals, so the best
// goal order (all n! of them) bounds each result from below; STRAP's A* attains it.
TEST(SearchTest, BestGoalOrderBoundsEveryPlannerWithoutDependencies) {
  int tested = 0;
  for (std::uint64_t seed = 1; tested < 6 && seed < 400; ++seed) {
    const RobotType robot = tested % 2 ? RobotType::kMobile : RobotType::kStationary;
    const Instance inst = randomInstance(5, 0.08, robot, 9000 + seed);
    if (hasDependencies(inst)) continue;
    ++tested;
    std::vector<int> order(inst.size());
    std::iota(order.begin(), order.end(), 0);
    double best = std::numeric_limits<double>::infinity();
    do {
      std::vector<Action> a;
      for (int k : order) a.push_back({inst.disk(k).id, inst.disk(k).start, inst.disk(k).goal});
      best = std::min(best, planCost(inst, a).total);
    } while (std::next_permutation(order.begin(), order.end()));

    const Termination budget = Termination::iterations(3000);
    const Plan strap = runPlanner("strap", inst, Termination::iterations(100000), seed, {"goal_attempt=false", "refine=false"});
    expectSound(inst, strap, "strap");
    EXPECT_NEAR(strap.cost.total, best, 1e-9 * best);
    for (const char* name : {"orla", "mcts", "strap", "trlb"}) {
      const Plan p = runPlanner(name, inst, budget, seed);
      expectSound(inst, p, name);
      EXPECT_GE(p.cost.total, best * (1 - 1e-9)) << name;
    }
  }
  EXPECT_EQ(tested, 6);
}

TEST(SearchTest, PlansAreSoundOnSeededInstancesForBothRobots) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> planners = {
      {"orla", {}}, {"orla", {"goal_attempt=true"}}, {"mcts", {}}, {"strap", {}},
      {"strap", {"goal_attempt=false"}}, {"strap", {"refine=false"}}};
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile})
    for (int n : {4, 6, 8})
      for (const auto& [name, opts] : planners) {
        const Instance inst = randomInstance(n, 0.3, robot, 31 * n + static_cast<int>(robot));
        // pure A* (no goal attempts) needs room to reach the goal by itself
        const bool pure = (name == "orla" && opts.empty()) || (name == "strap" && opts == std::vector<std::string>{"goal_attempt=false"});
        if (pure && n > 6) continue;  // kept fast; the benchmark covers larger n
        const Plan p = runPlanner(name, inst, Termination::iterations(pure ? 200000 : 400).withTimeLimit(10), 7, opts);
        expectSound(inst, p, name + " n=" + std::to_string(n));
      }
}

TEST(SearchTest, SameSeedSamePlan) {
  const Instance inst = randomInstance(7, 0.3, RobotType::kMobile, 5);
  for (const char* name : {"orla", "mcts", "strap"}) {
    const Plan a = runPlanner(name, inst, Termination::iterations(300), 11);
    const Plan b = runPlanner(name, inst, Termination::iterations(300), 11);
    ASSERT_EQ(a.actions.size(), b.actions.size()) << name;
    for (std::size_t i = 0; i < a.actions.size(); ++i) {
      EXPECT_EQ(a.actions[i].object, b.actions[i].object) << name;
      EXPECT_EQ(a.actions[i].pick, b.actions[i].pick) << name;
      EXPECT_EQ(a.actions[i].place, b.actions[i].place) << name;
    }
    EXPECT_EQ(a.stats.iterations, b.stats.iterations) << name;
  }
}

// buffer_samples_factor k (with buffer_samples 0) is k n samples: the same plan and counters as
// buffer_samples = k n, and not those of n samples.
TEST(SearchTest, BufferSamplesFactorIsThatManyTimesN) {
  const Instance inst = randomInstance(7, 0.3, RobotType::kMobile, 3);
  const Termination budget = Termination::iterations(60);
  const Plan factor = runPlanner("strap", inst, budget, 5, {"buffer_samples_factor=3"});
  const Plan fixed = runPlanner("strap", inst, budget, 5, {"buffer_samples=21"});
  const Plan plain = runPlanner("strap", inst, budget, 5);
  expectSound(inst, factor, "factor 3");
  EXPECT_EQ(factor.cost.total, fixed.cost.total);
  EXPECT_EQ(factor.stats.counters, fixed.stats.counters);
  EXPECT_NE(factor.stats.counters, plain.stats.counters);
}

// The default profile gives a blocked object max(buffer_samples_min = 10, n) samples, the paper
// profile n: at n = 5 the default plans as buffer_samples = 10 does and paper as 5; at n = 13
// the floor is below n and the profiles' searches agree.
TEST(SearchTest, BufferSamplesHaveAFloorOfTenInTheDefaultProfileOnly) {
  const Termination budget = Termination::iterations(60);
  const Instance small = randomInstance(5, 0.3, RobotType::kMobile, 4);
  const Plan deflt = runPlanner("strap", small, budget, 5);
  expectSound(small, deflt, "default n = 5");
  EXPECT_EQ(deflt.stats.counters,
            runPlanner("strap", small, budget, 5, {"buffer_samples=10"}).stats.counters);
  const Plan paper =
      runPlanner("strap", small, budget, 5, {"profile=paper", "goal_attempt_improved=true"});
  EXPECT_EQ(paper.stats.counters,
            runPlanner("strap", small, budget, 5, {"buffer_samples=5"}).stats.counters);
  EXPECT_NE(paper.stats.counters, deflt.stats.counters);

  const Instance large = randomInstance(13, 0.3, RobotType::kMobile, 4);
  EXPECT_EQ(runPlanner("strap", large, budget, 5).stats.counters,
            runPlanner("strap", large, budget, 5, {"buffer_samples_min=0"}).stats.counters);
}

TEST(SearchTest, IterationBudgetIsHonoured) {
  const Instance inst = randomInstance(9, 0.3, RobotType::kStationary, 8);
  for (const char* name : {"orla", "mcts", "strap"}) {
    const Plan p = runPlanner(name, inst, Termination::iterations(25), 3);
    EXPECT_LE(p.stats.iterations, 25u) << name;
  }
}

// STRAP's root goal attempt is TRLB's own run (same generator state, same limit), so its
// plan is never worse than TRLB's.
TEST(SearchTest, StrapIsNeverWorseThanTrlb) {
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile})
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const Instance inst = randomInstance(6 + static_cast<int>(seed), 0.3, robot, 400 + seed);
      const Plan trlb = runPlanner("trlb", inst, Termination::timeLimit(5), seed);
      const Plan strap = runPlanner("strap", inst, Termination::iterations(50).withTimeLimit(5), seed);
      ASSERT_EQ(trlb.status, SolveStatus::kSolved);
      expectSound(inst, strap, "strap");
      EXPECT_LE(strap.cost.total, trlb.cost.total * (1 + 1e-12)) << "seed " << seed;
      // its first plan is TRLB's
      EXPECT_DOUBLE_EQ(strap.stats.trace.front().cost, trlb.cost.total) << "seed " << seed;
    }
}

TEST(SearchTest, OpenListBudgetPrunesAndIsCounted) {
  const Instance inst = randomInstance(8, 0.3, RobotType::kStationary, 12);
  const Plan s = runPlanner("strap", inst, Termination::iterations(300), 1, {"max_open=40", "goal_attempt=false"});
  EXPECT_GT(s.stats.counters.at("pruned_by_budget"), 0);
  const Plan o = runPlanner("orla", inst, Termination::iterations(300), 1, {"max_open=40"});
  EXPECT_GT(o.stats.counters.at("pruned_by_budget"), 0);
  const Plan m = runPlanner("mcts", inst, Termination::iterations(3000), 1, {"max_nodes=50"});
  EXPECT_GT(m.stats.counters.at("tree_full"), 0);
  expectSound(inst, m, "mcts");
}

TEST(SearchTest, TimeLimitHonouredWithin50msOnSixtyObjects) {
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile}) {
    const Instance inst = randomInstance(60, 0.3, robot, 60);
    for (const char* name : {"orla", "mcts", "strap"}) {
      const Plan p = runPlanner(name, inst, Termination::timeLimit(0.1), 1);
      EXPECT_LT(p.stats.planning_time_s, 0.15) << name;
    }
  }
}

TEST(SearchTest, StopFlagEndsTheSearch) {
  const Instance inst = randomInstance(40, 0.3, RobotType::kStationary, 41);
  std::atomic<bool> stop{true};
  for (const char* name : {"orla", "mcts", "strap"}) {
    const Plan p = runPlanner(name, inst, Termination().withStopFlag(&stop), 1);
    EXPECT_LT(p.stats.planning_time_s, 0.05) << name;
  }
}

TEST(SearchTest, ScriptedSwapSceneIsSolvedBetterThanTheScript) {
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile}) {
    const Instance inst = testing::swapScene(robot);
    const double scripted = planCost(inst, testing::swapScenePlan()).total;
    for (const char* name : {"orla", "mcts", "strap"}) {
      const Plan p = runPlanner(name, inst, Termination::iterations(2000), 2);
      expectSound(inst, p, name);
      EXPECT_GE(p.actions.size(), 5u) << name;  // 4 objects, at least one buffer
      EXPECT_LT(p.cost.total, scripted) << name;
    }
  }
}

TEST(SearchTest, AlreadySolvedInstanceGivesTheEmptyPlan) {
  InstanceDef def;
  def.disks = {{0, 0.1, {0.3, 0.3}, {0.3, 0.3}}, {1, 0.1, {0.7, 0.7}, {0.7, 0.7}}};
  const Instance inst = Instance::create(def);
  for (const char* name : {"orla", "mcts", "strap"}) {
    const Plan p = runPlanner(name, inst, Termination::iterations(10), 1);
    EXPECT_EQ(p.status, SolveStatus::kSolved) << name;
    EXPECT_TRUE(p.actions.empty()) << name;
  }
}

// ---- MCTS progressive widening (widening_k, widening_alpha) ---------------------------------

// A plan's bytes with the fields that measure time zeroed.
std::string bytesWithoutTimes(Plan plan) {
  plan.stats.planning_time_s = plan.stats.time_to_first_s = plan.stats.time_to_best_s = 0;
  for (TracePoint& point : plan.stats.trace) point.seconds = 0;
  return planToJson(plan).dump();
}

// Widening gives one node several buffer poses for one object clearing one goal; without it
// (profile=paper) every such choice has one sampled pose.
TEST(SearchTest, MctsWideningSamplesMoreThanOneBufferPosePerObjectAtANode) {
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile}) {
    const Instance inst = randomInstance(7, 0.3, robot, 17);
    const Termination budget = Termination::iterations(3000);
    const Plan wide = runPlanner("mcts", inst, budget, 4, {"widening_k=1", "widening_alpha=0.5"});
    expectSound(inst, wide, "mcts widening");
    EXPECT_GT(wide.stats.counters.at("widened_children"), 0);
    EXPECT_GE(wide.stats.counters.at("max_buffer_samples"), 2);
    const Plan paper = runPlanner("mcts", inst, budget, 4, {"profile=paper"});
    expectSound(inst, paper, "mcts paper");
    EXPECT_EQ(paper.stats.counters.at("widened_children"), 0);
    EXPECT_EQ(paper.stats.counters.at("max_buffer_samples"), 1);
    EXPECT_LT(wide.stats.counters.at("widened_children"), wide.stats.counters.at("tree_nodes"));
  }
}

// A larger k or alpha widens more within the same budget.
TEST(SearchTest, MctsWideningGrowsWithKAndAlpha) {
  const Instance inst = randomInstance(7, 0.3, RobotType::kStationary, 23);
  const Termination budget = Termination::iterations(2000);
  auto widened = [&](const std::vector<std::string>& o) {
    return runPlanner("mcts", inst, budget, 2, o).stats.counters.at("widened_children");
  };
  EXPECT_LT(widened({"widening_k=0.5", "widening_alpha=0.5"}),
            widened({"widening_k=2", "widening_alpha=0.5"}));
  EXPECT_LT(widened({"widening_k=1", "widening_alpha=0.25"}),
            widened({"widening_k=1", "widening_alpha=0.75"}));
}

TEST(SearchTest, MctsWithWideningSameSeedSameBytes) {
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile}) {
    const Instance inst = randomInstance(8, 0.3, robot, 29);
    const Termination budget = Termination::iterations(1500);
    const std::vector<std::string> o = {"widening_k=2", "widening_alpha=0.5"};
    const Plan a = runPlanner("mcts", inst, budget, 9, o);
    const Plan b = runPlanner("mcts", inst, budget, 9, o);
    expectSound(inst, a, "mcts widening");
    EXPECT_GT(a.stats.counters.at("widened_children"), 0);
    EXPECT_EQ(bytesWithoutTimes(a), bytesWithoutTimes(b));
  }
}

// profile=paper is the paper's MCTS, one sampled pose per object and node, whatever the
// default widening: the same bytes as widening switched off explicitly; and widening_k wins
// over the profile when given.
TEST(SearchTest, MctsPaperProfileHasNoWidening) {
  const Instance inst = randomInstance(7, 0.3, RobotType::kMobile, 31);
  const Termination budget = Termination::iterations(1500);
  const Plan paper = runPlanner("mcts", inst, budget, 6, {"profile=paper"});
  const Plan off = runPlanner("mcts", inst, budget, 6, {"widening_k=0"});
  const Json a = planToJson(paper), b = planToJson(off);
  EXPECT_EQ(a["actions"], b["actions"]);
  EXPECT_EQ(a["stats"]["counters"], b["stats"]["counters"]);
  EXPECT_EQ(a["stats"]["iterations"], b["stats"]["iterations"]);
  EXPECT_EQ(a["cost"], b["cost"]);
  const Plan given = runPlanner("mcts", inst, budget, 6, {"profile=paper", "widening_k=1"});
  EXPECT_GT(given.stats.counters.at("widened_children"), 0);
}

TEST(SearchTest, MctsWideningOptionsAreChecked) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"widening_k=-1", "widening_k: must be >= 0"},
      {"widening_k=inf", "widening_k"},
      {"widening_alpha=0", "widening_alpha: must be in (0, 1]"},
      {"widening_alpha=1.5", "widening_alpha: must be in (0, 1]"}};
  for (const auto& [option, message] : bad) {
    try {
      tabletopPlanners().create("mcts", {option});
      ADD_FAILURE() << option << " was taken";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace rearrange::tabletop
