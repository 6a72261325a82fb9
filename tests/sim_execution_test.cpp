// Executed goal accuracy of plans in Bullet, determinism of reports, and failures reported
// with their action index rather than crashes.
#include <gtest/gtest.h>

#include "rearrange/sim/executor.h"
#include "rearrange/tabletop/io.h"
#include "support/tabletop_scenes.h"

namespace rearrange::sim {
namespace {

namespace tt = rearrange::tabletop;

tt::Plan planOf(std::vector<tt::Action> actions) {
  return testing::scriptedPlan(std::move(actions));
}

tt::Instance withRobot(const tt::Instance& inst, tt::RobotType type) {
  tt::InstanceDef def = inst.definition();
  def.robot.type = type;
  return tt::Instance::create(def);
}

void expectAccurate(const SimReport& r) {
  EXPECT_TRUE(r.success);
  EXPECT_TRUE(r.failures.empty()) << r.failures.front().kind << ": " << r.failures.front().message;
  EXPECT_LT(r.max_goal_error_mm, 5.0);
  for (const ObjectResult& o : r.objects) {
    EXPECT_LT(o.goal_error_mm, 5.0) << "object " << o.id;
    EXPECT_FALSE(o.disturbed) << "object " << o.id;
    EXPECT_TRUE(o.at_rest) << "object " << o.id;
  }
  ASSERT_FALSE(r.actions.empty());
  for (const ActionResult& a : r.actions) EXPECT_TRUE(a.completed);
}

TEST(SimExecution, ScriptedSwapSceneWithTheStationaryArm) {
  const tt::Instance inst = tt::readInstanceFile(std::string(REARRANGE_SCENES) + "/swap4.json");
  const tt::Plan plan = tt::readPlanFile(std::string(REARRANGE_SCENES) + "/swap4.plan.json");
  const SimReport r = simulatePlan(inst, plan);
  expectAccurate(r);
  EXPECT_EQ(r.robot, "stationary");
  EXPECT_EQ(r.base_path, 0.0);
  // the tool path is planar travel plus nothing much: within 10% of the cost model's
  EXPECT_NEAR(r.ee_path / r.model_travel, 1.0, 0.1);
}

TEST(SimExecution, ScriptedSwapSceneWithTheMobileManipulator) {
  const tt::Instance inst =
      withRobot(tt::readInstanceFile(std::string(REARRANGE_SCENES) + "/swap4.json"), tt::RobotType::kMobile);
  const tt::Plan plan = tt::readPlanFile(std::string(REARRANGE_SCENES) + "/swap4.plan.json");
  const SimReport r = simulatePlan(inst, plan);
  expectAccurate(r);
  EXPECT_EQ(r.robot, "mobile");
  // the base drives at a clearance, so its path is longer than the perimeter distance
  EXPECT_GT(r.base_path, r.model_travel);
}

TEST(SimExecution, SecondRunGivesAnIdenticalReport) {
  const tt::Instance inst = testing::swapScene();
  const tt::Plan plan = planOf(testing::swapScenePlan());
  Json a = reportToJson(simulatePlan(inst, plan));
  Json b = reportToJson(simulatePlan(inst, plan));
  a.erase("wall_time_s");
  b.erase("wall_time_s");
  EXPECT_EQ(a.dump(), b.dump());
}

TEST(SimExecution, PickOutOfReachOnABigTableIsAFailureOfThatAction) {
  tt::InstanceDef def;
  def.table = {3.0, 3.0};
  def.robot = {tt::RobotType::kStationary, {1.5, 0.0}};
  def.disks = {{0, 0.06, {1.5, 0.3}, {1.2, 0.3}}, {1, 0.06, {1.5, 2.8}, {1.2, 2.8}}};
  const tt::Instance inst = tt::Instance::create(def);
  const SimReport r = simulatePlan(inst, planOf({{0, {1.5, 0.3}, {1.2, 0.3}}, {1, {1.5, 2.8}, {1.2, 2.8}}}));
  EXPECT_FALSE(r.success);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0].action, 1);
  EXPECT_EQ(r.failures[0].kind, sim::FailureKind::kUnreachable);
  // the first action was executed
  ASSERT_EQ(r.actions.size(), 2u);
  EXPECT_TRUE(r.actions[0].completed);
  EXPECT_FALSE(r.actions[1].completed);
  EXPECT_LT(r.objects[0].goal_error_mm, 5.0);
}

TEST(SimExecution, UnknownObjectIsAnInvalidAction) {
  const tt::Instance inst = testing::swapScene();
  std::vector<tt::Action> actions = testing::swapScenePlan();
  actions[1].object = 42;
  const SimReport r = simulatePlan(inst, planOf(actions));
  EXPECT_FALSE(r.success);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0].action, 1);
  EXPECT_EQ(r.failures[0].kind, sim::FailureKind::kInvalidAction);
}

TEST(SimExecution, PickWhereThereIsNoObjectIsAFailedGrasp) {
  const tt::Instance inst = testing::swapScene();
  const SimReport r = simulatePlan(inst, planOf({{1, {0.7, 0.2}, {0.8, 0.2}}}));
  ASSERT_FALSE(r.failures.empty());
  EXPECT_EQ(r.failures[0].action, 0);
  EXPECT_EQ(r.failures[0].kind, sim::FailureKind::kGraspFailed);
  EXPECT_FALSE(r.success);
}

TEST(SimExecution, PlaceOntoAnotherObjectIsACollision) {
  const tt::Instance inst = testing::swapScene();
  // object 1 put down on object 2
  const SimReport r = simulatePlan(inst, planOf({{1, {0.7, 0.5}, {0.52, 0.2}}}));
  EXPECT_FALSE(r.success);
  ASSERT_FALSE(r.failures.empty());
  EXPECT_EQ(r.failures[0].action, 0);
  EXPECT_EQ(r.failures[0].kind, sim::FailureKind::kCollision);
  EXPECT_TRUE(r.objects[2].disturbed);
}

// The robot collides with the table too: a mobile base driven closer to the table than its
// half width runs into the table's edge, a collision of the action that drove it there.
TEST(SimExecution, ABaseDrivenIntoTheTableIsACollisionOfThatAction) {
  const tt::Instance inst = withRobot(testing::swapScene(), tt::RobotType::kMobile);
  SimConfig cfg;
  cfg.mobile.clearance = 0.06;  // the base's half width is 0.07 m
  const SimReport r = simulatePlan(inst, planOf({{1, {0.7, 0.5}, {0.7, 0.8}}}), cfg);
  EXPECT_FALSE(r.success);
  ASSERT_FALSE(r.failures.empty());
  EXPECT_EQ(r.failures[0].kind, FailureKind::kCollision);
  EXPECT_NE(r.failures[0].message.find("touched the table"), std::string::npos) << r.failures[0].message;
}

TEST(SimExecution, ReportHasTheDocumentedFields) {
  const Json j = reportToJson(simulatePlan(testing::swapScene(), planOf({testing::swapScenePlan()[0]})));
  for (const char* key : {"success", "max_goal_error_mm", "objects", "ee_path_m", "base_path_m", "model_travel",
                          "sim_time_s", "wall_time_s", "failures"})
    EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_EQ(j["objects"].size(), 4u);
  for (const char* key : {"id", "final", "goal_error_mm", "disturbed"}) EXPECT_TRUE(j["objects"][0].contains(key)) << key;
  EXPECT_EQ(j["objects"][0]["final"].size(), 3u);
}

}  // namespace
}  // namespace rearrange::sim
