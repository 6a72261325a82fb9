// Execution with standing positions at real scale (issue 16 item 5): on a seeded instance with
// robot.reach on a 2 m x 1 m table, a mobile-reach plan and a STRAP plan with optimised stands
// execute with success and every object within the regression suite's bound (tests/
// sim_regression_test), from the plans' stands, at world_scale = stand_reach / reach; the base
// passes the corners the plan's way passes and drives within 10% of the plan's travel plus
// those corners' quarter circles (and, less its own corner arcs, within 10% of the travel). A stand
// out of reach is "unreachable" before anything moves; a plan without stands on an instance without
// reach runs as before (stop at the closest boundary point, world_scale 0.4, no stand fields).
// A large disk at world scale 0.6 is placed from its stand and carried clear of the base. About
// 12 s in Release.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "rearrange/common/rng.h"
#include "rearrange/common/termination.h"
#include "rearrange/sim/executor.h"
#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/stands.h"
#include "rearrange/tabletop/validator.h"
#include "support/executed_accuracy.h"

namespace rearrange::sim {
namespace {

namespace tt = rearrange::tabletop;

tt::Instance reachInstance(std::optional<double> reach, std::uint64_t seed = 1, int objects = 9) {
  tt::GeneratorDef def;
  def.objects = objects;
  def.density = 0.25;
  def.robot = tt::RobotType::kMobile;
  def.table = {2.0, 1.0};
  def.robot_start = tt::Vec2(1.0, 0.0);
  def.reach = reach;
  Rng rng(seed);
  return tt::generateInstance(def, rng);
}

tt::Plan planWith(const std::string& planner, const tt::Instance& inst, std::uint64_t iterations) {
  Rng rng(1);
  return tt::tabletopPlanners()
      .create(planner, {})
      ->solve(inst, Termination::iterations(iterations).withTimeLimit(30), rng);
}

bool hasStands(const tt::Plan& plan) {
  for (const tt::Action& a : plan.actions)
    if (a.pick_stand || a.place_stand) return true;
  return false;
}

// What tests/sim_regression_test asks of an executed plan, and the base travel against the plan's.
void expectExecutedFromStands(const tt::Instance& inst, const tt::Plan& plan) {
  ASSERT_EQ(plan.status, tt::SolveStatus::kSolved);
  ASSERT_TRUE(hasStands(plan));
  ASSERT_TRUE(tt::validatePlan(inst, plan.actions).valid);
  const SimReport r = simulatePlan(inst, plan);
  rearrange::testing::expectExecutedAccurately(r);
  EXPECT_DOUBLE_EQ(r.world_scale, robots::kMobileKr5StandReach / *inst.robot().reach);
  EXPECT_DOUBLE_EQ(r.model_travel, tt::planCost(inst, plan.actions).travel);
  ASSERT_GT(r.model_travel, 0);
  // corner arcs: a quarter circle of the base's clearance per corner passed
  const SimConfig cfg;
  EXPECT_NEAR(r.base_corner_path, r.base_corners * cfg.mobile.clearance * M_PI / 2 / r.world_scale,
              1e-12);
  // the base passes the corners the plan's way passes, and drives what the plan asks of it
  EXPECT_EQ(r.base_corners, r.model_corners);
  EXPECT_NEAR(r.model_base_path,
              r.model_travel + r.model_corners * cfg.mobile.clearance * M_PI / 2 / r.world_scale,
              1e-12);
  EXPECT_NEAR(r.base_path, r.model_base_path, 0.1 * r.model_base_path);
  EXPECT_NEAR(r.base_path - r.base_corner_path, r.model_travel, 0.1 * r.model_travel)
      << "base path " << r.base_path << " with " << r.base_corners << " corners";
  const Json j = reportToJson(r);
  EXPECT_DOUBLE_EQ(j.at("base_travel_ratio").get<double>(), r.base_path / r.model_travel);
  EXPECT_DOUBLE_EQ(j.at("base_path_ratio").get<double>(), r.base_path / r.model_base_path);
  ::testing::Test::RecordProperty("base_path", std::to_string(r.base_path));
  ::testing::Test::RecordProperty("model_travel", std::to_string(r.model_travel));
}

TEST(StandsExecution, MobileReachPlanExecutesFromItsStands) {
  const tt::Instance inst = reachInstance(0.6);
  expectExecutedFromStands(inst, planWith("mobile-reach", inst, 2000));
}

TEST(StandsExecution, StrapPlanWithOptimisedStandsExecutesFromThem) {
  const tt::Instance inst = reachInstance(0.6);
  tt::Plan plan = planWith("strap", inst, 200);
  ASSERT_EQ(plan.status, tt::SolveStatus::kSolved);
  const tt::StandsResult stands = tt::optimizeStands(inst, plan.actions);
  ASSERT_TRUE(stands.feasible) << stands.reason;
  plan.actions = stands.actions;
  expectExecutedFromStands(inst, plan);
}

TEST(StandsExecution, AStandOutOfReachIsUnreachableBeforeAnythingMoves) {
  const tt::Instance inst = reachInstance(0.6);
  const tt::Disk& d = inst.disk(0);
  // the stand on the boundary farthest round from the pick: more than the table's width away
  const tt::Table& t = inst.table();
  const double s =
      tt::perimeterCoordinate(t, tt::closestBoundaryPoint(t, d.start)) + t.perimeter() / 2;
  tt::Plan plan;
  plan.actions.push_back(tt::Action{d.id, d.start, d.goal, tt::boundaryPoint(t, s), std::nullopt});
  ASSERT_GT((*plan.actions[0].pick_stand - d.start).norm(), *inst.robot().reach);
  const SimReport r = simulatePlan(inst, plan);
  EXPECT_FALSE(r.success);
  ASSERT_FALSE(r.failures.empty());
  EXPECT_EQ(r.failures[0].kind, FailureKind::kUnreachable);
  EXPECT_EQ(r.failures[0].action, 0);
  EXPECT_LT(r.base_path, 1e-6);
}

// #16's drop at real scale: reach 0.5 runs at world_scale 0.6, where the 0.146-unit disk of
// `rearrange generate --objects 9 --density 0.3 --robot mobile --table 2,1 --reach 0.5 --seed 3`
// (object 7) is 8.8 cm in radius. Its mobile-reach plan's first action picks and places it
// from one stand: the executor used to fold the arm back to the carry posture between them
// (the grasp left the base a few micrometres off its stop), where the disk's near edge reached
// 2.8 cm into the base box and was pushed out of the cup (object_dropped). The second action
// drives with it held, carried clear of the base. Both execute within the regression's bound.
TEST(StandsExecution, ALargeDiskIsPlacedFromItsStandAndCarriedClearOfTheBase) {
  tt::InstanceDef def;
  def.table = tt::Table{2.0, 1.0};
  def.robot = tt::Robot(tt::RobotType::kMobile, tt::Vec2(1.0, 0.0), 0.5);
  def.disks.push_back(tt::Disk{7, 0.146, tt::Vec2(0.6010, 0.2331), tt::Vec2(1.5, 0.25)});
  const tt::Instance inst = tt::Instance::create(def);
  const tt::Vec2 stand(1.0, 0.0), middle(0.6257, 0.1613);
  tt::Plan plan;
  plan.actions.push_back(tt::Action{7, inst.disk(0).start, middle, stand, stand});
  plan.actions.push_back(tt::Action{7, middle, inst.disk(0).goal, stand, tt::Vec2(1.5, 0.0)});
  ASSERT_TRUE(tt::validatePlan(inst, plan.actions).valid);
  const SimReport r = simulatePlan(inst, plan);
  EXPECT_DOUBLE_EQ(r.world_scale, 0.6);
  rearrange::testing::expectExecutedAccurately(r);
  ASSERT_EQ(r.actions.size(), 2u);
  EXPECT_LT(r.actions[0].base_path, 1e-3);  // no drive between a pick and a place from one stand
  EXPECT_NEAR(r.actions[1].base_path, 0.5, 0.05);
}

TEST(StandsExecution, WorldScaleFollowsReachUnlessGiven) {
  SimConfig cfg;
  EXPECT_DOUBLE_EQ(worldScaleFor(reachInstance(0.6), cfg), robots::kMobileKr5StandReach / 0.6);
  EXPECT_DOUBLE_EQ(worldScaleFor(reachInstance(std::nullopt), cfg), 0.4);
  cfg.world_scale = 0.7;
  cfg.scale_to_reach = false;
  EXPECT_DOUBLE_EQ(worldScaleFor(reachInstance(0.6), cfg), 0.7);
  const SimConfig scaled = scaledFor(reachInstance(0.6), SimConfig{});
  EXPECT_FALSE(scaled.scale_to_reach);
  EXPECT_DOUBLE_EQ(scaled.world_scale, robots::kMobileKr5StandReach / 0.6);
}

// Without reach and stands nothing changes: the report has no stand fields, and a plan whose
// stands are the closest boundary points executes exactly as the plan without them (the stop
// today's executor drives to) but for those fields.
TEST(StandsExecution, WithoutReachOrStandsTheReportIsAsBefore) {
  const tt::Instance inst = reachInstance(std::nullopt, 3, 5);
  const tt::Plan plan = planWith("strap", inst, 50);
  ASSERT_EQ(plan.status, tt::SolveStatus::kSolved);
  ASSERT_FALSE(hasStands(plan));
  Json plain = reportToJson(simulatePlan(inst, plan));
  EXPECT_EQ(plain.at("world_scale").get<double>(), 0.4);
  for (const char* key : {"base_travel_ratio", "base_path_ratio", "base_corners",
                          "base_corner_path_m", "model_corners", "model_base_path_m"})
    EXPECT_FALSE(plain.contains(key)) << key;
  tt::Plan closest = plan;
  for (tt::Action& a : closest.actions) {
    a.pick_stand = tt::closestBoundaryPoint(inst.table(), a.pick);
    a.place_stand = tt::closestBoundaryPoint(inst.table(), a.place);
  }
  Json with = reportToJson(simulatePlan(inst, closest));
  EXPECT_TRUE(with.contains("base_travel_ratio"));
  for (Json* j : {&plain, &with})
    for (const char* key : {"wall_time_s", "base_travel_ratio", "base_path_ratio", "base_corners",
                            "base_corner_path_m", "model_corners", "model_base_path_m"})
      j->erase(key);
  EXPECT_EQ(plain.dump(), with.dump());
}

}  // namespace
}  // namespace rearrange::sim
