// Cost models against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>

#include "rearrange/tabletop/cost.h"

namespace rearrange::tabletop {
namespace {

Instance makeInstance(RobotType type, Table table, Vec2 robot, std::vector<Disk> disks, double mc = 1.0) {
  InstanceDef def;
  def.table = table;
  def.robot = Robot{type, robot};
  def.manipulation_cost = mc;
  def.disks = std::move(disks);
  return Instance::create(std::move(def));
}

TEST(PerimeterTest, ClosestBoundaryPointPicksNearestSide) {
  const Table t{2.0, 1.0};
  EXPECT_TRUE(closestBoundaryPoint(t, Vec2(0.5, 0.1)).isApprox(Vec2(0.5, 0.0)));
  EXPECT_TRUE(closestBoundaryPoint(t, Vec2(1.95, 0.5)).isApprox(Vec2(2.0, 0.5)));
  EXPECT_TRUE(closestBoundaryPoint(t, Vec2(1.0, 0.8)).isApprox(Vec2(1.0, 1.0)));
  EXPECT_TRUE(closestBoundaryPoint(t, Vec2(0.1, 0.5)).isApprox(Vec2(0.0, 0.5)));
  // outside the table: clamped onto the rectangle
  EXPECT_TRUE(closestBoundaryPoint(t, Vec2(-1.0, -0.5)).isApprox(Vec2(0.0, 0.0)));
  EXPECT_TRUE(closestBoundaryPoint(t, Vec2(3.0, 0.4)).isApprox(Vec2(2.0, 0.4)));
}

TEST(PerimeterTest, TiesGoToBottomThenRightThenTopThenLeft) {
  const Table t{1.0, 1.0};
  EXPECT_TRUE(closestBoundaryPoint(t, Vec2(0.5, 0.5)).isApprox(Vec2(0.5, 0.0)));
  // equidistant from top and right: right comes first
  EXPECT_TRUE(closestBoundaryPoint(t, Vec2(0.9, 0.9)).isApprox(Vec2(1.0, 0.9)));
  // equidistant from top and left: top comes first
  const Vec2 b = closestBoundaryPoint(t, Vec2(0.1, 0.9));
  EXPECT_NEAR(b.y(), 1.0, 1e-12);
}

TEST(PerimeterTest, CoordinatesRunCounterClockwise) {
  const Table t{2.0, 1.0};
  EXPECT_DOUBLE_EQ(perimeterCoordinate(t, Vec2(0.5, 0.0)), 0.5);
  EXPECT_DOUBLE_EQ(perimeterCoordinate(t, Vec2(2.0, 0.25)), 2.25);
  EXPECT_DOUBLE_EQ(perimeterCoordinate(t, Vec2(1.5, 1.0)), 3.5);
  EXPECT_DOUBLE_EQ(perimeterCoordinate(t, Vec2(0.0, 0.25)), 5.75);
}

TEST(PerimeterTest, DistanceAroundACorner) {
  const Table t{1.0, 1.0};
  // (0.9, 0.5) -> right side at 0.5 up; (0.5, 0.9) -> top side; around corner (1, 1)
  EXPECT_NEAR(perimeterDistance(t, Vec2(0.9, 0.5), Vec2(0.5, 0.9)), 1.0, 1e-12);
  // same side: plain difference
  EXPECT_NEAR(perimeterDistance(t, Vec2(0.2, 0.1), Vec2(0.7, 0.05)), 0.5, 1e-12);
}

TEST(PerimeterTest, TheOtherWayRoundIsShorter) {
  const Table t{2.0, 1.0};  // perimeter 6
  // left side at y = 0.2 (coordinate 5.8) and bottom at x = 0.3 (coordinate 0.3): the
  // counter-clockwise difference is 5.5, the way through the corner (0, 0) is 0.2 + 0.3
  EXPECT_NEAR(perimeterDistance(t, Vec2(0.1, 0.2), Vec2(0.3, 0.05)), 0.5, 1e-12);
  // opposite sides of a long table: 1.0 + 1.0 + 1.0 either way (from the middle of bottom
  // to the middle of top, W/2 + H + W/2 = 3)
  EXPECT_NEAR(perimeterDistance(t, Vec2(1.0, 0.1), Vec2(1.0, 0.9)), 3.0, 1e-12);
}

TEST(TravelModelTest, StationaryIsEuclidean) {
  const TravelModel tc(RobotType::kStationary, Table{1, 1});
  EXPECT_NEAR(tc(Vec2(0.1, 0.1), Vec2(0.4, 0.5)), 0.5, 1e-12);
}

// The scripted swap scene of scenes/swap4: costs worked out by hand.
std::vector<Disk> swapDisks() {
  return {{0, 0.06, {0.3, 0.5}, {0.7, 0.5}},
          {1, 0.06, {0.7, 0.5}, {0.3, 0.5}},
          {2, 0.06, {0.5, 0.2}, {0.5, 0.8}},
          {3, 0.06, {0.5, 0.8}, {0.2, 0.2}}};
}
std::vector<Action> swapPlan() {
  return {{1, {0.7, 0.5}, {0.8, 0.2}},
          {0, {0.3, 0.5}, {0.7, 0.5}},
          {1, {0.8, 0.2}, {0.3, 0.5}},
          {3, {0.5, 0.8}, {0.2, 0.2}},
          {2, {0.5, 0.2}, {0.5, 0.8}}};
}

TEST(PlanCostTest, StationaryByHand) {
  const Instance inst = makeInstance(RobotType::kStationary, {1, 1}, {0.5, 0.0}, swapDisks(), 0.001);
  const PlanCost c = planCost(inst, swapPlan());
  // start->pick, pick->place for each action, legs: sqrt(.29) sqrt(.1) | sqrt(.34) .4 |
  // sqrt(.1) sqrt(.34) | sqrt(.13) sqrt(.45) | .3 .6
  const double travel = std::sqrt(0.29) + std::sqrt(0.1) + std::sqrt(0.34) + 0.4 + std::sqrt(0.1) +
                        std::sqrt(0.34) + std::sqrt(0.13) + std::sqrt(0.45) + 0.3 + 0.6;
  EXPECT_NEAR(c.travel, travel, 1e-12);
  EXPECT_NEAR(c.travel, 4.668538, 1e-6);
  EXPECT_NEAR(c.manipulation, 0.005, 1e-15);
  EXPECT_NEAR(c.total, travel + 0.005, 1e-12);
}

TEST(PlanCostTest, MobileByHand) {
  const Instance inst = makeInstance(RobotType::kMobile, {1, 1}, {0.5, 0.0}, swapDisks(), 1.0);
  const PlanCost c = planCost(inst, swapPlan());
  // boundary coordinates (counter-clockwise from (0,0), perimeter 4):
  // start 0.5; (0.7,0.5) right 1.5; (0.8,0.2) bottom 0.8; (0.3,0.5) left 3.5;
  // (0.5,0.8) top 2.5; (0.2,0.2) bottom 0.2 (tie bottom/left goes to bottom); (0.5,0.2) 0.5
  // legs: 0.5->1.5 =1.0, 1.5->0.8 =0.7 | 0.8->3.5 =1.3, 3.5->1.5 =2.0 | 1.5->0.8 =0.7,
  // 0.8->3.5 =1.3 | 3.5->2.5 =1.0, 2.5->0.2 =1.7 | 0.2->0.5 =0.3, 0.5->2.5 =2.0
  EXPECT_NEAR(c.travel, 12.0, 1e-12);
  EXPECT_NEAR(c.manipulation, 5.0, 1e-15);
  EXPECT_NEAR(c.total, 17.0, 1e-12);
}

TEST(PlanCostTest, MobileTravelRunsBetweenTheGivenStands) {
  const Instance inst = makeInstance(RobotType::kMobile, {1, 1}, {0.5, 0.0}, swapDisks(), 1.0);
  std::vector<Action> plan = swapPlan();
  // every location served from the start's point (0.5, 0): no travel at all
  for (Action& a : plan) a.pick_stand = a.place_stand = Vec2(0.5, 0.0);
  EXPECT_NEAR(planCost(inst, plan).travel, 0.0, 1e-15);
  EXPECT_NEAR(planCost(inst, plan).total, 5.0, 1e-15);
  // one stand given: the first pick from (1, 0) (coordinate 1.0) instead of (0.7,0.5)'s 1.5;
  // the place (0.8, 0.2) projects onto x = 1 (1 - 0.8 rounds below 0.2), coordinate 1.2: legs
  // 0.5->1.0 = 0.5 and 1.0->1.2 = 0.2 instead of 1.0 and 0.3 (MobileByHand's 12.0 - 0.6)
  plan = swapPlan();
  plan[0].pick_stand = Vec2(1.0, 0.0);
  EXPECT_NEAR(planCost(inst, plan).travel, 11.4, 1e-12);
  // a stand given as the closest boundary point itself costs what the default costs
  plan = swapPlan();
  plan[1].place_stand = Vec2(1.0, 0.5);
  EXPECT_EQ(planCost(inst, plan).travel, planCost(inst, swapPlan()).travel);
}

TEST(PlanCostTest, StationaryIgnoresStands) {
  const Instance inst = makeInstance(RobotType::kStationary, {1, 1}, {0.5, 0.0}, swapDisks());
  std::vector<Action> plan = swapPlan();
  for (Action& a : plan) a.pick_stand = a.place_stand = Vec2(0.0, 0.0);
  EXPECT_EQ(planCost(inst, plan).total, planCost(inst, swapPlan()).total);
}

TEST(PlanCostTest, EmptyPlanCostsNothing) {
  const Instance inst = makeInstance(RobotType::kStationary, {1, 1}, {0.5, 0.0}, swapDisks());
  const PlanCost c = planCost(inst, {});
  EXPECT_EQ(c.total, 0.0);
}

TEST(LowerBoundTest, CountsOnlyObjectsAwayFromGoal) {
  std::vector<Disk> disks = swapDisks();
  disks.push_back({7, 0.05, {0.1, 0.9}, {0.1, 0.9}});  // already at goal
  const Instance inst = makeInstance(RobotType::kStationary, {1, 1}, {0.5, 0.0}, disks, 0.5);
  // 4 objects away: 4 * 0.5 + 0.4 + 0.4 + 0.6 + sqrt(0.09 + 0.36)
  EXPECT_NEAR(lowerBound(inst), 2.0 + 1.4 + std::sqrt(0.45), 1e-12);
  const Instance mobile = makeInstance(RobotType::kMobile, {1, 1}, {0.5, 0.0}, disks, 0.5);
  // left 3.5 <-> right 1.5: 2.0 each; bottom 0.5 -> top 2.5: 2.0; top 2.5 -> bottom 0.2: 1.7
  EXPECT_NEAR(lowerBound(mobile), 2.0 + 2.0 + 2.0 + 2.0 + 1.7, 1e-12);
}

}  // namespace
}  // namespace rearrange::tabletop
