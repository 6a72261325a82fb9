// The stand optimiser (issue 16): reachable arcs by hand, exactness against a brute force over a
// fine grid of stands, never a higher cost than the plan it is given, and the case without reach.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "rearrange/common/rng.h"
#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/sampling.h"
#include "rearrange/tabletop/stands.h"
#include "rearrange/tabletop/validator.h"
#include "support/tabletop_scenes.h"

namespace rearrange::tabletop {
namespace {

Instance withReach(const Instance& inst, std::optional<double> reach, Vec2 robot_start = {0.5, 0.0}) {
  InstanceDef def = inst.definition();
  def.robot = Robot{RobotType::kMobile, robot_start, reach};
  return Instance::create(def);
}

TEST(BoundaryArcsTest, PointsAndCoordinatesRoundTrip) {
  const Table t{2.0, 1.0};
  for (double s : {0.0, 0.5, 2.0, 2.7, 3.0, 4.5, 5.0, 5.9}) {
    const Vec2 p = boundaryPoint(t, s);
    EXPECT_NEAR(perimeterCoordinate(t, p), s, 1e-12) << s;
    EXPECT_NEAR((closestBoundaryPoint(t, p) - p).norm(), 0.0, 1e-12) << s;
  }
  EXPECT_NEAR((boundaryPoint(t, 6.5) - Vec2(0.5, 0)).norm(), 0.0, 1e-12);  // modulo the perimeter
  EXPECT_NEAR((boundaryPoint(t, -1.0) - Vec2(0, 1)).norm(), 0.0, 1e-12);
}

TEST(BoundaryArcsTest, ByHand) {
  const Table t{1.0, 1.0};
  // the centre, 0.5 from every side: a chord of half-length sqrt(0.6^2 - 0.5^2) on each
  const double h = std::sqrt(0.36 - 0.25);
  const auto centre = reachableArcs(t, {0.5, 0.5}, 0.6);
  ASSERT_EQ(centre.size(), 4u);
  for (int side = 0; side < 4; ++side) {
    EXPECT_NEAR(centre[side].from, side + 0.5 - h, 1e-12);
    EXPECT_NEAR(centre[side].length, 2 * h, 1e-12);
  }
  // beyond the corners' distance sqrt(0.5): all the boundary
  const auto all = reachableArcs(t, {0.5, 0.5}, 0.75);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].from, 0.0);
  EXPECT_EQ(all[0].length, 4.0);
  // near the origin's corner: the pieces of the bottom and left sides join across the origin
  const double c = std::sqrt(0.09 - 0.01);
  const auto corner = reachableArcs(t, {0.1, 0.1}, 0.3);
  ASSERT_EQ(corner.size(), 1u);
  EXPECT_NEAR(corner[0].from, 4.0 - (0.1 + c), 1e-12);
  EXPECT_NEAR(corner[0].length, 2 * (0.1 + c), 1e-12);
  // near the corner (1, 0): bottom and right join at coordinate 1
  const auto right = reachableArcs(t, {0.9, 0.1}, 0.3);
  ASSERT_EQ(right.size(), 1u);
  EXPECT_NEAR(right[0].from, 0.9 - c, 1e-12);
  EXPECT_NEAR(right[0].length, 2 * (0.1 + c), 1e-12);
  // out of reach of every side
  EXPECT_TRUE(reachableArcs(t, {0.5, 0.5}, 0.49).empty());
}

// --- exactness against a brute force over a fine grid of stands -----------------------------

// Locations in plan order (pick, place, pick, ...).
std::vector<Vec2> locationsOf(const std::vector<Action>& actions) {
  std::vector<Vec2> out;
  for (const Action& a : actions) {
    out.push_back(a.pick);
    out.push_back(a.place);
  }
  return out;
}

// The cheapest travel over every sequence of stands drawn from G evenly spaced boundary points,
// each within reach of its location: the minimum over all G^L sequences, taken layer by layer.
// Written from the problem statement: its own boundary points and perimeter distance.
double gridOptimum(const Instance& inst, const std::vector<Vec2>& locations, int G) {
  const double W = inst.table().width, H = inst.table().height, P = 2 * (W + H);
  const auto point = [&](double s) -> Vec2 {
    if (s <= W) return {s, 0};
    if (s <= W + H) return {W, s - W};
    if (s <= 2 * W + H) return {2 * W + H - s, H};
    return {0, P - s};
  };
  const auto around = [&](double a, double b) { return std::min(std::fabs(a - b), P - std::fabs(a - b)); };
  // the start's coordinate, by its own nearest side
  const Vec2 r = inst.robot().start;
  const double to_side[4] = {r.y(), W - r.x(), H - r.y(), r.x()};
  const double start_s[4] = {r.x(), W + r.y(), 2 * W + H - r.x(), P - r.y()};
  int side = 0;
  for (int k = 1; k < 4; ++k)
    if (to_side[k] < to_side[side]) side = k;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> cost(G, inf);
  bool first = true;
  for (const Vec2& x : locations) {
    std::vector<double> next(G, inf);
    for (int j = 0; j < G; ++j) {
      const double sj = P * j / G;
      if ((point(sj) - x).norm() > *inst.robot().reach) continue;
      if (first) {
        next[j] = around(start_s[side], sj);
        continue;
      }
      for (int k = 0; k < G; ++k)
        if (cost[k] < inf) next[j] = std::min(next[j], cost[k] + around(P * k / G, sj));
    }
    cost = std::move(next);
    first = false;
  }
  return *std::min_element(cost.begin(), cost.end());
}

// The reach circle of a location grazes a side (a piece of boundary shorter than `piece` that
// does not run into a corner), where a grid of that spacing may miss the optimum's stand.
// The reach circle of a location grazes a side or a corner, leaving a piece of boundary shorter
// than about `piece`, where a grid of that spacing may miss the optimum's stand.
bool grazes(const Table& t, const std::vector<Vec2>& locations, double reach, double piece) {
  const Vec2 corners[4] = {{0, 0}, {t.width, 0}, {t.width, t.height}, {0, t.height}};
  for (const Vec2& x : locations) {
    const double across[4] = {x.y(), t.width - x.x(), t.height - x.y(), x.x()};
    for (double a : across)
      if (a <= reach && 2 * std::sqrt(reach * reach - a * a) < piece) return true;
    for (const Vec2& c : corners)
      if (std::fabs((x - c).norm() - reach) < piece) return true;
  }
  return false;
}

TEST(StandOptimiserTest, ExactAgainstABruteForceOverAFineGrid) {
  const int G = 1200;
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    Rng rng(seed);
    const Table table = seed % 2 ? Table{1.0, 1.0} : Table{2.0, 1.0};
    // 1 to 3 actions between random points, reach from 0.3 to past the middle of the table
    std::vector<Action> actions;
    const int m = 1 + static_cast<int>(seed % 3);
    const auto randomPoint = [&] { return Vec2(table.width * uniform01(rng), table.height * uniform01(rng)); };
    for (int k = 0; k < m; ++k) actions.push_back({k, randomPoint(), randomPoint()});
    const double reach = 0.3 + 0.5 * uniform01(rng);
    InstanceDef def;
    def.table = table;
    def.robot = Robot{RobotType::kMobile, randomPoint(), reach};
    const Instance inst = Instance::create(def);
    const std::vector<Vec2> locations = locationsOf(actions);
    const double spacing = table.perimeter() / G;
    const StandsResult r = optimizeStands(inst, actions);
    const double grid = gridOptimum(inst, locations, G);
    SCOPED_TRACE("seed " + std::to_string(seed));
    if (!std::isfinite(grid)) {
      // no grid point reaches some location: the optimiser may still find the thin arc
      if (!r.feasible) {
        EXPECT_GE(r.action_index, 0);
      }
      continue;
    }
    ASSERT_TRUE(r.feasible) << r.reason;
    // never more than the brute force; and no further below it than rounding each optimal stand
    // to its nearest grid point can cost (2 spacings per leg)
    EXPECT_LE(r.cost.travel, grid + 1e-9);
    if (!grazes(table, locations, reach, 8 * spacing)) {
      EXPECT_GE(r.cost.travel, grid - 2 * spacing * static_cast<double>(locations.size()) - 1e-9);
      ++compared;
    }
    // every stand on the boundary and within reach (the optimiser adds 1e-9 to the reach; the
    // validator allows 1e-6)
    for (std::size_t k = 0; k < r.actions.size(); ++k) {
      const Action& a = r.actions[k];
      ASSERT_TRUE(a.pick_stand && a.place_stand);
      EXPECT_LE((a.pick - *a.pick_stand).norm(), reach + 1e-8);
      EXPECT_LE((a.place - *a.place_stand).norm(), reach + 1e-8);
      EXPECT_NEAR((closestBoundaryPoint(table, *a.pick_stand) - *a.pick_stand).norm(), 0.0, 1e-9);
      EXPECT_NEAR((closestBoundaryPoint(table, *a.place_stand) - *a.place_stand).norm(), 0.0, 1e-9);
    }
    EXPECT_EQ(r.cost.total, planCost(inst, r.actions).total);
  }
  EXPECT_GE(compared, 80);
}

// --- never raises the cost ---------------------------------------------------------------------

TEST(StandOptimiserTest, NeverRaisesThePlansCost) {
  int improved = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    Rng rng(seed);
    GeneratorDef def;
    def.objects = 4 + static_cast<int>(seed % 5);
    def.density = 0.25;
    def.robot = RobotType::kMobile;
    const Instance generated = generateInstance(def, rng);
    auto planner = tabletopPlanners().create(seed % 2 ? "trlb" : "strap");
    const Plan plan = planner->solve(generated, Termination::iterations(200).withTimeLimit(10), rng);
    ASSERT_EQ(plan.status, SolveStatus::kSolved);
    // reach 0.5 lets the closest boundary point serve every location of the 1 m table
    for (std::optional<double> reach : {std::optional<double>(), std::optional<double>(0.5),
                                        std::optional<double>(0.8)}) {
      const Instance inst = withReach(generated, reach);
      ASSERT_TRUE(validatePlan(inst, plan.actions).valid);
      const StandsResult r = optimizeStands(inst, plan.actions);
      ASSERT_TRUE(r.feasible) << r.reason;
      const ValidationResult v = validatePlan(inst, r.actions);
      ASSERT_TRUE(v.valid) << v.reason;
      EXPECT_EQ(v.cost.total, r.cost.total);
      EXPECT_LE(r.cost.total, planCost(inst, plan.actions).total);
      if (r.cost.total < planCost(inst, plan.actions).total - 1e-9) ++improved;
      // and optimising again changes nothing
      EXPECT_LE(optimizeStands(inst, r.actions).cost.total, r.cost.total);
    }
  }
  EXPECT_GT(improved, 20);  // it does something
}

TEST(StandOptimiserTest, KeepsGivenStandsThatAreAlreadyOptimal) {
  const Instance inst = withReach(testing::swapScene(RobotType::kMobile), std::nullopt);
  std::vector<Action> plan = testing::swapScenePlan();
  for (Action& a : plan) a.pick_stand = a.place_stand = Vec2(0.5, 0.0);
  const StandsResult r = optimizeStands(inst, plan);
  ASSERT_TRUE(r.feasible);
  EXPECT_EQ(r.cost.travel, 0.0);
  for (std::size_t k = 0; k < plan.size(); ++k) EXPECT_EQ(*r.actions[k].pick_stand, *plan[k].pick_stand);
}

// --- without reach -------------------------------------------------------------------------------

TEST(StandOptimiserTest, WithoutReachOneStandServesEverything) {
  for (const Vec2& start : {Vec2(0.5, 0.0), Vec2(1.3, 0.4), Vec2(0.2, 0.9)}) {
    const Instance inst = withReach(testing::swapScene(RobotType::kMobile), std::nullopt, start);
    const StandsResult r = optimizeStands(inst, testing::swapScenePlan());
    ASSERT_TRUE(r.feasible);
    const Vec2 at = closestBoundaryPoint(inst.table(), start);
    for (const Action& a : r.actions) {
      EXPECT_EQ(*a.pick_stand, at);
      EXPECT_EQ(*a.place_stand, at);
    }
    EXPECT_EQ(r.cost.travel, 0.0);
    EXPECT_EQ(r.cost.total, r.cost.manipulation);
    EXPECT_TRUE(validatePlan(inst, r.actions).valid);
  }
}

// --- what it cannot do -----------------------------------------------------------------------

TEST(StandOptimiserTest, ALocationOutOfEveryStandsReachIsReported) {
  // the first pick, (0.7, 0.5), is 0.3 from the nearest side: no stand reaches it with 0.25
  const Instance inst = withReach(testing::swapScene(RobotType::kMobile), 0.25);
  StandsResult r = optimizeStands(inst, testing::swapScenePlan());
  EXPECT_FALSE(r.feasible);
  EXPECT_EQ(r.action_index, 0);
  EXPECT_NE(r.reason.find("action 0: pick [0.7, 0.5] is farther than robot.reach 0.25"), std::string::npos)
      << r.reason;
  // the same for a place, later in the plan
  std::vector<Action> plan = {{2, {0.5, 0.2}, {0.5, 0.2}}, {2, {0.5, 0.2}, {0.5, 0.6}}};
  r = optimizeStands(inst, plan);
  EXPECT_EQ(r.action_index, 1);
  EXPECT_NE(r.reason.find("action 1: place [0.5, 0.6]"), std::string::npos) << r.reason;
}

TEST(StandOptimiserTest, ALocationAtExactlyTheReachIsReached) {
  // (0.7, 0.5) is 1 - 0.7 = 0.30000000000000004 from x = 1: the validator accepts reach 0.3
  const Instance inst = withReach(testing::swapScene(RobotType::kMobile), 0.3);
  ASSERT_TRUE(validatePlan(inst, testing::swapScenePlan()).valid);
  const StandsResult r = optimizeStands(inst, testing::swapScenePlan());
  ASSERT_TRUE(r.feasible) << r.reason;
  EXPECT_TRUE(validatePlan(inst, r.actions).valid);
  EXPECT_LE(r.cost.total, planCost(inst, testing::swapScenePlan()).total);
}

TEST(StandOptimiserTest, AStationaryRobotHasNoStands) {
  EXPECT_THROW(optimizeStands(testing::swapScene(), testing::swapScenePlan()), std::invalid_argument);
}

TEST(StandOptimiserTest, SameInputSameStands) {
  const Instance inst = withReach(testing::swapScene(RobotType::kMobile), 0.35);
  const StandsResult a = optimizeStands(inst, testing::swapScenePlan());
  const StandsResult b = optimizeStands(inst, testing::swapScenePlan());
  ASSERT_TRUE(a.feasible) << a.reason;
  for (std::size_t k = 0; k < a.actions.size(); ++k) {
    EXPECT_EQ(*a.actions[k].pick_stand, *b.actions[k].pick_stand);
    EXPECT_EQ(*a.actions[k].place_stand, *b.actions[k].place_stand);
  }
}

}  // namespace
}  // namespace rearrange::tabletop
