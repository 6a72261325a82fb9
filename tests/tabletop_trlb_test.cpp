// TRLB specifics: the running-buffer-minimising primitive plan on known graphs and against
// brute force, the post-processing, the reusable local solver from intermediate arrangements,
// and the public TRLB disk suite (skipped when ../shared is absent).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

#include "rearrange/common/input_error.h"
#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/trlb.h"
#include "rearrange/tabletop/trlb_import.h"
#include "tabletop/trlb_infeasible.h"
#include "tabletop/trlb_primitive.h"
#include "rearrange/tabletop/validator.h"

namespace rearrange::tabletop {
namespace {

DependencyGraph graphOf(int n, const std::vector<std::pair<int, int>>& edges) {
  DependencyGraph g;
  g.successors.assign(n, {});
  for (int i = 0; i < n; ++i) g.objects.push_back(i);
  for (auto [from, to] : edges) g.successors[from].push_back(to);
  return g;
}

// n vertices, each ordered pair an edge with probability p (draws from rng, row by row)
DependencyGraph randomGraph(int n, double p, Rng& rng) {
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j && uniform01(rng) < p) edges.push_back({i, j});
  return graphOf(n, edges);
}

DependencyGraph complete(int n) {
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j) edges.push_back({i, j});
  return graphOf(n, edges);
}

// Replays steps on the abstract problem: every object reaches its goal exactly once, only after
// each of its successors has left its start; returns the largest number in buffers at once, or
// -1 when the steps are not a valid primitive plan.
int replayRunningBuffer(const DependencyGraph& g, const std::vector<PrimitiveStep>& steps) {
  const int n = static_cast<int>(g.successors.size());
  std::vector<int> state(n, 0);  // 0 start, 1 buffer, 2 goal
  int in_buffer = 0, peak = 0;
  for (const PrimitiveStep& s : steps) {
    if (s.to_buffer) {
      if (state[s.object] != 0) return -1;
      state[s.object] = 1;
      peak = std::max(peak, ++in_buffer);
      continue;
    }
    if (state[s.object] == 2) return -1;
    for (int b : g.successors[s.object])
      if (state[b] == 0) return -1;
    if (state[s.object] == 1) --in_buffer;
    state[s.object] = 2;
  }
  for (int o : g.objects)
    if (state[o] != 2) return -1;
  return peak;
}

// The running buffer of one goal order, as TRLB defines a step's cost.
int orderRunningBuffer(const DependencyGraph& g, const std::vector<int>& order) {
  const int n = static_cast<int>(g.successors.size());
  std::vector<char> placed(n, 0), buffered(n, 0);
  int size = 0, worst = 0;
  for (int next : order) {
    const bool was = buffered[next];
    if (was) {
      buffered[next] = 0;
      --size;
    }
    for (int s : g.successors[next])
      if (!placed[s] && s != next && !buffered[s]) {
        buffered[s] = 1;
        ++size;
      }
    worst = std::max({worst, size + (was ? 1 : 0)});
    placed[next] = 1;
  }
  return worst;
}

TEST(TrlbRunningBuffer, KnownGraphs) {
  struct Case {
    const char* name;
    DependencyGraph graph;
    int running_buffer;
  };
  const std::vector<Case> cases = {
      {"no edges", graphOf(3, {}), 0},
      {"chain 0->1->2", graphOf(3, {{0, 1}, {1, 2}}), 0},
      {"two-cycle", graphOf(2, {{0, 1}, {1, 0}}), 1},
      {"three-cycle", graphOf(3, {{0, 1}, {1, 2}, {2, 0}}), 1},
      {"two disjoint two-cycles", graphOf(4, {{0, 1}, {1, 0}, {2, 3}, {3, 2}}), 1},
      {"complete on 3", complete(3), 2},
      {"complete on 4", complete(4), 3},
      {"cycle with a tail", graphOf(4, {{0, 1}, {1, 0}, {2, 0}, {3, 2}}), 1},
  };
  RunningBufferPlanner rbm;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Rng rng(1);
    std::vector<PrimitiveStep> steps;
    ASSERT_TRUE(rbm.plan(c.graph, rng, Termination(), steps));
    EXPECT_EQ(rbm.runningBuffer(), c.running_buffer);
    EXPECT_EQ(replayRunningBuffer(c.graph, steps), c.running_buffer);
  }
}

TEST(TrlbRunningBuffer, DagOrderNeedsNoBuffer) {
  // 0 -> 1 -> 2: 2 must leave first, then 1, then 0
  RunningBufferPlanner rbm;
  Rng rng(3);
  std::vector<PrimitiveStep> steps;
  ASSERT_TRUE(rbm.plan(graphOf(3, {{0, 1}, {1, 2}}), rng, Termination(), steps));
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[0].object, 2);
  EXPECT_EQ(steps[1].object, 1);
  EXPECT_EQ(steps[2].object, 0);
  for (const auto& s : steps) EXPECT_FALSE(s.to_buffer);
}

TEST(TrlbRunningBuffer, ExactSearchMatchesBruteForceOnRandomGraphs) {
  RunningBufferPlanner exact;  // no state budget: exact RBM
  RunningBufferPlanner budgeted(50, 2);
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    Rng rng(seed);
    const int n = 2 + static_cast<int>(uniformIndex(rng, 5));  // 2..6
    const DependencyGraph g = randomGraph(n, 0.4, rng);
    // brute force: the best order is the best over all permutations that respect nothing
    // but the cost (components need not be kept together for the minimum)
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    int best = n;
    do best = std::min(best, orderRunningBuffer(g, order));
    while (std::next_permutation(order.begin(), order.end()));
    std::vector<PrimitiveStep> steps;
    ASSERT_TRUE(exact.plan(g, rng, Termination(), steps));
    EXPECT_EQ(exact.runningBuffer(), best) << "seed " << seed;
    EXPECT_EQ(replayRunningBuffer(g, steps), exact.runningBuffer()) << "seed " << seed;
    // a budget may cost a buffer, never validity
    ASSERT_TRUE(budgeted.plan(g, rng, Termination(), steps));
    EXPECT_GE(budgeted.runningBuffer(), best);
    EXPECT_GE(replayRunningBuffer(g, steps), 0) << "seed " << seed;
  }
}

TEST(TrlbRunningBuffer, LargeDenseGraphStaysWithinItsBudget) {
  // a complete graph on 40 vertices: exhaustive proofs at small limits would never end
  RunningBufferPlanner rbm(2000, 2);
  Rng rng(5);
  std::vector<PrimitiveStep> steps;
  const DependencyGraph g = complete(40);
  ASSERT_TRUE(rbm.plan(g, rng, Termination::timeLimit(5.0), steps));
  EXPECT_EQ(rbm.runningBuffer(), 39);
  EXPECT_EQ(replayRunningBuffer(g, steps), 39);
}

TEST(TrlbRunningBuffer, DeadEndsAreNotStoredAsStates) {
  // on a complete graph every first step buffers all others: below limit k - 1 the root's
  // children are all dead ends, recognised without a state, so each such limit stores the root
  // alone (storing them took k + 1 states per limit)
  const int k = 20;
  RunningBufferPlanner rbm;
  Rng rng(2);
  std::vector<PrimitiveStep> steps;
  ASSERT_TRUE(rbm.plan(complete(k), rng, Termination(), steps));
  EXPECT_EQ(rbm.runningBuffer(), k - 1);
  EXPECT_EQ(replayRunningBuffer(complete(k), steps), k - 1);
  // k - 1 roots, then at limit k - 1: the root, its k children, and one child per later step
  // (every object left is free once the first is placed)
  EXPECT_EQ(rbm.statesCreated(), static_cast<std::uint64_t>(3 * k - 1));
}

// The popcnt path of the one-word search and dive and the portable one take the same steps:
// the same plan, running buffer, states and children weighed on random graphs whose cycles
// need buffers and retries (components of up to 40 objects, the default budget and retries).
TEST(TrlbRunningBuffer, PopcntAndPortableCountingGiveTheSamePlans) {
  RunningBufferPlanner hw(3000, 8), portable(3000, 8);
  hw.usePopcnt(true);
  portable.usePopcnt(false);
  int with_buffers = 0;  // graphs whose plan needs two running buffers or more
  std::uint64_t states = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Rng gen(seed);
    const int n = 8 + static_cast<int>(uniformIndex(gen, 33));  // 8..40
    const DependencyGraph g = randomGraph(n, 3.0 / n, gen);
    Rng rng_hw(seed), rng_portable(seed);
    std::vector<PrimitiveStep> a, b;
    ASSERT_TRUE(hw.plan(g, rng_hw, Termination(), a));
    ASSERT_TRUE(portable.plan(g, rng_portable, Termination(), b));
    SCOPED_TRACE("seed " + std::to_string(seed));
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].object, b[i].object);
      EXPECT_EQ(a[i].to_buffer, b[i].to_buffer);
    }
    EXPECT_EQ(hw.runningBuffer(), portable.runningBuffer());
    EXPECT_EQ(hw.statesCreated(), portable.statesCreated());
    EXPECT_EQ(hw.childrenWeighed(), portable.childrenWeighed());
    EXPECT_EQ(rng_hw(), rng_portable());  // the same draws
    with_buffers += hw.runningBuffer() >= 2 ? 1 : 0;
    states += hw.statesCreated();
  }
  // the graphs exercise the search: buffers, retries and tens of thousands of states (40 and
  // 49060 today)
  EXPECT_GE(with_buffers, 30);
  EXPECT_GT(states, 10000u);
}

TEST(TrlbPostProcess, DropsNullMovesAndMergesMovesOfOneObject) {
  std::vector<Action> a = {
      {1, {0.1, 0.1}, {0.1, 0.1}},                               // null: dropped
      {2, {0.2, 0.2}, {0.3, 0.3}}, {2, {0.3, 0.3}, {0.4, 0.4}},  // merged into 0.2 -> 0.4
      {3, {0.5, 0.5}, {0.6, 0.6}}, {4, {0.7, 0.7}, {0.8, 0.8}},
      {4, {0.8, 0.8}, {0.7, 0.7}},  // cancels the move before it ...
      {3, {0.6, 0.6}, {0.9, 0.9}},  // ... so 3's two moves become one
  };
  postProcessActions(a);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].object, 2);
  EXPECT_TRUE(samePose(a[0].pick, {0.2, 0.2}));
  EXPECT_TRUE(samePose(a[0].place, {0.4, 0.4}));
  EXPECT_EQ(a[1].object, 3);
  EXPECT_TRUE(samePose(a[1].pick, {0.5, 0.5}));
  EXPECT_TRUE(samePose(a[1].place, {0.9, 0.9}));
}

// A random instance and TRLB's plan for it without post-processing.
std::pair<Instance, std::vector<Action>> rawPlan(int n, double density, std::uint64_t seed) {
  GeneratorDef def;
  def.objects = n;
  def.density = density;
  Rng rng(seed);
  Instance inst = generateInstance(def, rng);
  TrlbOptions raw;
  raw.post_process = false;
  TrlbSolver solver(inst, raw);
  TrlbResult r;
  EXPECT_EQ(solver.solve(Termination::timeLimit(5), rng, r), TrlbStatus::kSolved);
  return {std::move(inst), r.actions};
}

TEST(TrlbPostProcess, KeepsRandomValidPlansValidAndNeverLonger) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const auto [inst, actions] = rawPlan(20, 0.4, seed);
    ASSERT_TRUE(validatePlan(inst, actions).valid);
    std::vector<Action> processed = actions;
    postProcessActions(processed);
    EXPECT_LE(processed.size(), actions.size());
    EXPECT_TRUE(validatePlan(inst, processed).valid) << "seed " << seed;
  }
}

TEST(TrlbPostProcess, MergesTwoMovesOfOneObjectAcrossOthers) {
  InstanceDef def;
  def.table = {1.0, 1.0};
  def.manipulation_cost = 0.001;
  def.disks = {{0, 0.05, {0.1, 0.1}, {0.9, 0.9}}, {1, 0.05, {0.1, 0.9}, {0.9, 0.1}}};
  const Instance inst = Instance::create(def);
  // 0 makes a detour through (0.5, 0.5) while 1 moves: the detour goes
  std::vector<Action> plan = {{0, {0.1, 0.1}, {0.5, 0.5}},
                              {1, {0.1, 0.9}, {0.9, 0.1}},
                              {0, {0.5, 0.5}, {0.9, 0.9}}};
  ASSERT_TRUE(validatePlan(inst, plan).valid);
  const double before = actionsCost(inst, inst.robot().start, plan).total;
  EXPECT_TRUE(mergeRepeatedMoves(inst, inst.startArrangement(), inst.robot().start, plan));
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_TRUE(validatePlan(inst, plan).valid);
  EXPECT_LE(actionsCost(inst, inst.robot().start, plan).total, before);
  // a move in between lands on 0's first pick: 0 cannot wait there, but may go to its goal
  // at once (then 1's two moves become one)
  std::vector<Action> blocked = {{0, {0.1, 0.1}, {0.5, 0.5}},
                                 {1, {0.1, 0.9}, {0.1, 0.1}},
                                 {1, {0.1, 0.1}, {0.9, 0.1}},
                                 {0, {0.5, 0.5}, {0.9, 0.9}}};
  ASSERT_TRUE(validatePlan(inst, blocked).valid);
  EXPECT_TRUE(mergeRepeatedMoves(inst, inst.startArrangement(), inst.robot().start, blocked));
  ASSERT_EQ(blocked.size(), 2u);
  EXPECT_EQ(blocked[0].object, 0);
  EXPECT_TRUE(samePose(blocked[0].place, {0.9, 0.9}));
  EXPECT_TRUE(validatePlan(inst, blocked).valid);
  // nothing to merge: unchanged
  std::vector<Action> single = {{0, {0.1, 0.1}, {0.9, 0.9}}};
  EXPECT_FALSE(mergeRepeatedMoves(inst, inst.startArrangement(), inst.robot().start, single));
}

TEST(TrlbPostProcess, MergingKeepsDensePlansValidAndNeverDearer) {
  int shorter = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const auto [inst, actions] = rawPlan(10, 0.5, seed);
    ASSERT_TRUE(validatePlan(inst, actions).valid);
    std::vector<Action> merged = actions;
    postProcessActions(merged);
    const std::size_t before = merged.size();
    const double cost = actionsCost(inst, inst.robot().start, merged).total;
    mergeRepeatedMoves(inst, inst.startArrangement(), inst.robot().start, merged);
    EXPECT_TRUE(validatePlan(inst, merged).valid) << "seed " << seed;
    EXPECT_LE(actionsCost(inst, inst.robot().start, merged).total, cost + 1e-12);
    shorter += merged.size() < before ? 1 : 0;
  }
  EXPECT_GT(shorter, 0);
}

Instance denseInstance(int n, double density, RobotType robot, std::uint64_t seed) {
  GeneratorDef def;
  def.objects = n;
  def.density = density;
  def.robot = robot;
  Rng rng(seed);
  return generateInstance(def, rng);
}

// The arrangement after the first k actions of a plan.
Arrangement after(const Instance& inst, const std::vector<Action>& actions, std::size_t k) {
  Arrangement a = inst.startArrangement();
  for (std::size_t i = 0; i < k; ++i) a[inst.indexOf(actions[i].object)] = actions[i].place;
  return a;
}

TEST(TrlbLocalSolver, PlansFromIntermediateArrangementsWithObjectsInBuffers) {
  int with_buffers = 0;
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile})
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const Instance inst = denseInstance(25, 0.4, robot, seed);
      TrlbSolver solver(inst);  // one solver for every call: scratch memory is reused
      Rng rng(seed);
      TrlbResult full;
      ASSERT_EQ(solver.solve(Termination::timeLimit(5), rng, full), TrlbStatus::kSolved);
      for (std::size_t k : {std::size_t{1}, full.actions.size() / 3, full.actions.size() / 2}) {
        const Arrangement mid = after(inst, full.actions, k);
        for (std::size_t i = 0; i < inst.size(); ++i)
          if (!samePose(mid[i], inst.disk(i).start) && !samePose(mid[i], inst.disk(i).goal)) {
            ++with_buffers;
            break;
          }
        const Vec2 robot_at = k > 0 ? full.actions[k - 1].place : inst.robot().start;
        TrlbResult rest;
        ASSERT_EQ(
            solver.solve(mid, robot_at, Termination::iterations(500).withTimeLimit(5), rng, rest),
            TrlbStatus::kSolved);
        EXPECT_LE(rest.iterations, 500u);
        std::vector<Action> plan(full.actions.begin(), full.actions.begin() + static_cast<long>(k));
        plan.insert(plan.end(), rest.actions.begin(), rest.actions.end());
        const ValidationResult v = validatePlan(inst, plan);
        ASSERT_TRUE(v.valid) << v.reason;
        // the local cost counts travel from the robot's position
        const PlanCost prefix = actionsCost(inst, inst.robot().start,
                                            {plan.begin(), plan.begin() + static_cast<long>(k)});
        EXPECT_NEAR(prefix.total + rest.cost.total, v.cost.total, 1e-9 * (1 + v.cost.total));
      }
    }
  EXPECT_GT(with_buffers, 0) << "no intermediate arrangement had an object in a buffer";
}

TEST(TrlbLocalSolver, ReusedSolverMatchesAFreshOne) {
  const Instance inst = denseInstance(30, 0.4, RobotType::kStationary, 9);
  TrlbSolver reused(inst);
  TrlbResult r;
  for (std::uint64_t warmup = 1; warmup <= 3; ++warmup) {
    Rng rng(warmup);
    reused.solve(Termination::timeLimit(5), rng, r);
  }
  Rng a(77), b(77);
  TrlbResult x, y;
  ASSERT_EQ(reused.solve(Termination::timeLimit(5), a, x), TrlbStatus::kSolved);
  TrlbSolver fresh(inst);
  ASSERT_EQ(fresh.solve(Termination::timeLimit(5), b, y), TrlbStatus::kSolved);
  ASSERT_EQ(x.actions.size(), y.actions.size());
  for (std::size_t i = 0; i < x.actions.size(); ++i) {
    EXPECT_EQ(x.actions[i].object, y.actions[i].object);
    EXPECT_EQ(x.actions[i].pick, y.actions[i].pick);
    EXPECT_EQ(x.actions[i].place, y.actions[i].place);
  }
  EXPECT_EQ(x.cost.total, y.cost.total);
}

TEST(TrlbLocalSolver, AtTheGoalAlreadyIsSolvedWithoutIterations) {
  const Instance inst = denseInstance(10, 0.3, RobotType::kMobile, 2);
  TrlbSolver solver(inst);
  Rng rng(1);
  TrlbResult r;
  EXPECT_EQ(solver.solve(inst.goalArrangement(), {0.3, 0.0}, Termination::iterations(1), rng, r),
            TrlbStatus::kSolved);
  EXPECT_TRUE(r.actions.empty());
  EXPECT_EQ(r.iterations, 0u);
  EXPECT_EQ(r.cost.total, 0);
}

// Two disks of radius 0.25 that swap places on a table `width` x `height`.
Instance swapInstance(double width, double height) {
  InstanceDef def;
  def.table = {width, height};
  const double y = 0.25;
  def.disks = {{0, 0.25, {0.25, y}, {0.75, y}}, {1, 0.25, {0.75, y}, {0.25, y}}};
  return Instance::create(def);
}

TEST(TrlbInfeasibility, ANoRoomSwapIsProvenAtOnce) {
  // 1 x 0.5: each disk's only pose is its own, up to the contact tolerance; 1 x 0.6: each may
  // wiggle by 0.1 but neither gets past the other
  for (double height : {0.5, 0.6}) {
    const Instance inst = swapInstance(1.0, height);
    TrlbSolver solver(inst);
    Rng rng(1);
    TrlbResult r;
    EXPECT_EQ(solver.solve(Termination::iterations(1000), rng, r), TrlbStatus::kInfeasible)
        << height;
    EXPECT_LT(r.iterations, 100u);  // at the first extension that finds nothing new
    EXPECT_TRUE(r.actions.empty());
    EXPECT_NE(r.message.find("can never reach its goal"), std::string::npos) << r.message;
    const Plan plan = tabletopPlanners().create("trlb")->solve(inst, Termination::timeLimit(5), rng);
    EXPECT_EQ(plan.status, SolveStatus::kInfeasible);
    EXPECT_EQ(plan.stats.message, r.message);
  }
}

TEST(TrlbInfeasibility, RoomForOneBufferIsNotInfeasible) {
  // room for a third disk (1.6 wide), or room to pass (1.05 tall): solvable, and solved
  for (auto [width, height] : {std::pair{1.6, 0.5}, std::pair{1.0, 1.05}}) {
    const Instance inst = swapInstance(width, height);
    TrlbSolver solver(inst);
    Rng rng(2);
    TrlbResult r;
    ASSERT_EQ(solver.solve(Termination::iterations(2000), rng, r), TrlbStatus::kSolved)
        << width << " x " << height << ": " << r.message;
    EXPECT_TRUE(validatePlan(inst, r.actions).valid);
  }
}

TEST(TrlbInfeasibility, ExactRoomOnlyTimesOutWithoutAProof) {
  // 1.5 wide: solvable, but only by placing a disk exactly against the right wall, which
  // sampling never hits; no proof may fire, so the limit ends it
  const Instance inst = swapInstance(1.5, 0.5);
  TrlbSolver solver(inst);
  Rng rng(3);
  TrlbResult r;
  EXPECT_EQ(solver.solve(Termination::iterations(300), rng, r), TrlbStatus::kTimedOut);
  EXPECT_LE(r.iterations, 300u);
  EXPECT_GT(r.buffer_failures, 0u);
  EXPECT_TRUE(r.message.empty());
}

TEST(TrlbInfeasibility, NoProofOnSolvableInstances) {
  // the proof must never fire where a plan exists: dense random instances that TRLB solves,
  // from the start and from the goal
  for (double density : {0.4, 0.5, 0.55}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const Instance inst = denseInstance(12, density, RobotType::kStationary, seed);
      const DependencyGraph g = buildDependencyGraph(inst);
      EXPECT_EQ(proveInfeasible(inst, inst.startArrangement(), stronglyConnectedComponents(g)), "")
          << density << " " << seed;
      std::vector<int> everyone(inst.size());
      std::iota(everyone.begin(), everyone.end(), 0);
      std::vector<double> radii;
      for (std::size_t i = 0; i < inst.size(); ++i) radii.push_back(inst.radius(i));
      std::size_t budget = 1u << 24;
      EXPECT_EQ(proveGroupFrozen(inst.table(), radii, inst.goalArrangement(),
                                 inst.startArrangement(), everyone, 0.5 * radii[0], budget),
                -1);
    }
  }
}

TEST(TrlbInfeasibility, AFrozenGroupNeedsAFarGoal) {
  // packed tight, but every goal is within the wiggle room: nothing to prove
  const Instance inst = swapInstance(1.0, 0.5);
  std::vector<double> radii = {0.25, 0.25};
  std::size_t budget = 100000;
  const Arrangement near = {{0.25 + 1e-3, 0.25}, {0.75, 0.25}};
  EXPECT_EQ(proveGroupFrozen(inst.table(), radii, inst.startArrangement(), near, {0, 1}, 0.1,
                             budget),
            -1);
  EXPECT_EQ(proveGroupFrozen(inst.table(), radii, inst.startArrangement(),
                             inst.goalArrangement(), {0, 1}, 0.1, budget),
            0);
  // alone, a disk is not frozen: the other one might leave
  EXPECT_EQ(proveGroupFrozen(inst.table(), radii, inst.startArrangement(),
                             inst.goalArrangement(), {0}, 0.1, budget),
            -1);
}

TEST(TrlbLocalSolver, RejectsAnArrangementOfTheWrongSize) {
  const Instance inst = denseInstance(5, 0.2, RobotType::kStationary, 1);
  TrlbSolver solver(inst);
  Rng rng(1);
  TrlbResult r;
  EXPECT_THROW(solver.solve(Arrangement(4), {0, 0}, Termination::iterations(1), rng, r),
               std::invalid_argument);
}

TEST(TrlbPlanners, OptionsAreCheckedAndNamed) {
  const auto& registry = tabletopPlanners();
  EXPECT_THROW(registry.create("trlb", {"buffer_samples=0"}), InputError);
  EXPECT_THROW(registry.create("itrlb", {"max_runs=-1"}), InputError);
  EXPECT_THROW(registry.create("trlb", {"no_such_option=1"}), InputError);
  EXPECT_NO_THROW(registry.create("itrlb", {"max_runs=3", "dfs_states=0"}));
}

// profile=paper gives the options with a paper value that value; explicit options win over it,
// before or after it; the planner records its profile in the plan.
TEST(TrlbPlanners, PaperProfileSwitchesOffTheMergeAndTheRetries) {
  const std::vector<OptionSpec> specs = trlbOptionSpecs();
  const PlannerOptions paper = PlannerOptions::fromText(specs, {"profile=paper"}, "trlb");
  EXPECT_FALSE(paper.getBool("merge_repeated"));
  EXPECT_EQ(paper.getInt("dfs_retries"), 0);
  EXPECT_EQ(paper.getInt("buffer_samples"), 11);  // no paper value: the default
  const PlannerOptions fallback = PlannerOptions::fromText(specs, {}, "trlb");
  EXPECT_TRUE(fallback.getBool("merge_repeated"));
  EXPECT_EQ(fallback.getInt("dfs_retries"), 8);
  for (const std::vector<std::string>& order :
       {std::vector<std::string>{"dfs_retries=3", "profile=paper"}, {"profile=paper", "dfs_retries=3"}}) {
    const PlannerOptions o = PlannerOptions::fromText(specs, order, "trlb");
    EXPECT_EQ(o.getInt("dfs_retries"), 3);
    EXPECT_FALSE(o.getBool("merge_repeated"));
  }
  const Instance inst = denseInstance(8, 0.3, RobotType::kStationary, 2);
  Rng rng(1);
  const Plan plan = tabletopPlanners().create("trlb", {"profile=paper"})->solve(inst, Termination::iterations(2000), rng);
  EXPECT_EQ(plan.stats.profile, "paper");
  EXPECT_TRUE(validatePlan(inst, plan.actions).valid);
}

// The fewest-buffer retries (ours, off under profile=paper) send fewer objects to buffers, each
// an action: over seeded instances of 30 objects the paper profile's plans have more actions.
TEST(TrlbPlanners, ThePaperProfileBuffersMoreObjects) {
  std::size_t paper_actions = 0, default_actions = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Instance inst = denseInstance(30, 0.4, RobotType::kStationary, seed);
    for (const std::string profile : {"paper", "default"}) {
      Rng rng(seed);
      const Plan p = tabletopPlanners().create("trlb", {"profile=" + profile})->solve(inst, Termination::iterations(2000), rng);
      ASSERT_EQ(p.status, SolveStatus::kSolved);
      EXPECT_TRUE(validatePlan(inst, p.actions).valid);
      (profile == "paper" ? paper_actions : default_actions) += p.actions.size();
    }
  }
  EXPECT_LT(default_actions, paper_actions);
}

TEST(TrlbPlanners, IterativeTrlbNeverDoesWorseThanItsFirstRun) {
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile}) {
    const Instance inst = denseInstance(12, 0.3, robot, 4);
    Rng rng(8);
    const Plan plan =
        tabletopPlanners().create("itrlb")->solve(inst, Termination::iterations(60), rng);
    ASSERT_EQ(plan.status, SolveStatus::kSolved);
    ASSERT_GE(plan.stats.trace.size(), 1u);
    EXPECT_LE(plan.cost.total, plan.stats.trace.front().cost);
    EXPECT_GT(plan.stats.counters.at("runs"), 1);
  }
}

// Public TRLB disk suite: ordered pairs (a, a+1), as the benchmark uses them.
TEST(TrlbPublicSuite, ImportedPairsAreSolvedWithValidPlans) {
  const std::string root = std::string(REARRANGE_SHARED_DATA) + "/trlb-disks";
  if (!std::filesystem::is_directory(root)) GTEST_SKIP() << root << " is absent";
  int solved = 0;
  for (const char* d : {"0.2", "0.3", "0.4", "0.5"})
    for (const char* n : {"10", "30", "50"})
      for (int a = 0; a < 2; ++a) {
        auto file = [&](int id) {
          return root + "/D=" + d + "/n=" + n + "/" + std::to_string(id) + "_" + n + "_" + d +
                 ".json";
        };
        if (!std::filesystem::exists(file(a)) || !std::filesystem::exists(file(a + 1))) continue;
        for (RobotType robot : {RobotType::kStationary, RobotType::kMobile}) {
          TrlbImportDef def;
          def.robot = robot;
          const Instance inst = importTrlbPair(file(a), file(a + 1), def);
          Rng rng(deriveSeed(1, static_cast<std::uint64_t>(a)));
          const Plan plan =
              tabletopPlanners().create("trlb")->solve(inst, Termination::timeLimit(10), rng);
          SCOPED_TRACE(std::string("D=") + d + " n=" + n + " a=" + std::to_string(a));
          ASSERT_EQ(plan.status, SolveStatus::kSolved);
          const ValidationResult v = validatePlan(inst, plan.actions);
          ASSERT_TRUE(v.valid) << v.reason;
          EXPECT_NEAR(plan.cost.total, v.cost.total, 1e-9 * (1 + v.cost.total));
          EXPECT_LE(plan.actions.size(), 2 * inst.size());
          ++solved;
        }
      }
  EXPECT_GT(solved, 0);
}

// The speed work of issue #18 changed how TRLB works, not what it does: these pairs give the
// plans' lengths, search states and running buffers they gave before it (seed deriveSeed(1, a),
// as trlb_bench runs them).
TEST(TrlbPublicSuite, PlansAndSearchStatesAreThoseOfBeforeTheSpeedWork) {
  const std::string root = std::string(REARRANGE_SHARED_DATA) + "/trlb-disks";
  if (!std::filesystem::is_directory(root)) GTEST_SKIP() << root << " is absent";
  struct Pinned {
    const char* d;
    const char* n;
    int a;
    std::size_t actions;
    double states, running_buffer;
  };
  for (const Pinned& p : {Pinned{"0.3", "30", 2, 34, 154, 2}, Pinned{"0.3", "50", 4, 55, 208, 2},
                          Pinned{"0.4", "30", 0, 38, 1754, 2}, Pinned{"0.4", "50", 0, 62, 1691, 4},
                          Pinned{"0.4", "50", 2, 61, 2328, 4}, Pinned{"0.4", "50", 3, 54, 1348, 2}}) {
    auto file = [&](int id) {
      return root + "/D=" + p.d + "/n=" + p.n + "/" + std::to_string(id) + "_" + p.n + "_" + p.d + ".json";
    };
    if (!std::filesystem::exists(file(p.a)) || !std::filesystem::exists(file(p.a + 1))) continue;
    const Instance inst = importTrlbPair(file(p.a), file(p.a + 1), TrlbImportDef{});
    Rng rng(deriveSeed(1, static_cast<std::uint64_t>(p.a)));
    const Plan plan = tabletopPlanners().create("trlb")->solve(inst, Termination::timeLimit(10), rng);
    SCOPED_TRACE(std::string("D=") + p.d + " n=" + p.n + " a=" + std::to_string(p.a));
    ASSERT_EQ(plan.status, SolveStatus::kSolved);
    EXPECT_EQ(plan.actions.size(), p.actions);
    EXPECT_EQ(plan.stats.counters.at("dfs_states"), p.states);
    EXPECT_EQ(plan.stats.counters.at("running_buffer"), p.running_buffer);
    for (const char* work : {"pair_tests", "search_children", "buffer_tests"})
      EXPECT_GT(plan.stats.counters.at(work), 0) << work;
  }
}

// A solver's scratch comes from a per-thread pool: one left large by a bigger instance gives the
// same plan and the same work counters as the clean pool of a new thread.
TEST(TrlbPlanners, PooledScratchGivesThePlanOfACleanOne) {
  const Instance small = denseInstance(20, 0.4, RobotType::kStationary, 3);
  const Instance large = denseInstance(60, 0.4, RobotType::kStationary, 4);
  const auto solve = [](const Instance& inst) {
    Rng rng(11);
    return tabletopPlanners().create("trlb")->solve(inst, Termination::timeLimit(10), rng);
  };
  Plan clean;
  std::thread([&] { clean = solve(small); }).join();
  ASSERT_EQ(clean.status, SolveStatus::kSolved);
  ASSERT_EQ(solve(large).status, SolveStatus::kSolved);
  const Plan pooled = solve(small);
  ASSERT_EQ(pooled.actions.size(), clean.actions.size());
  for (std::size_t i = 0; i < clean.actions.size(); ++i) {
    EXPECT_EQ(pooled.actions[i].object, clean.actions[i].object);
    EXPECT_EQ(pooled.actions[i].pick, clean.actions[i].pick);
    EXPECT_EQ(pooled.actions[i].place, clean.actions[i].place);
  }
  for (const char* c : {"dfs_states", "pair_tests", "search_children", "buffer_tests", "tree_nodes"})
    EXPECT_EQ(pooled.stats.counters.at(c), clean.stats.counters.at(c)) << c;
}

}  // namespace
}  // namespace rearrange::tabletop
