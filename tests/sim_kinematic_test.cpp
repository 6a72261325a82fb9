// The kinematic robot (WorldDef::robot_dynamics = kKinematic): plans execute within the
// executed-accuracy bar of the regression suite for both robots, reruns are byte-identical, the
// report says which dynamics ran, a robot driven through the table or a disk is still a
// collision, and the lattice executor runs with it too.
#include <string>

#include <gtest/gtest.h>

#include "rearrange/lattice/io.h"
#include "rearrange/sim/executor.h"
#include "rearrange/sim/lattice_executor.h"
#include "rearrange/tabletop/io.h"
#include "support/executed_accuracy.h"
#include "support/regression_scenes.h"
#include "support/tabletop_scenes.h"

namespace rearrange::sim {
namespace {

namespace tt = rearrange::tabletop;

SimConfig kinematic() {
  SimConfig cfg;
  cfg.world.robot_dynamics = RobotDynamics::kKinematic;
  return cfg;
}

tt::Plan planOf(std::vector<tt::Action> actions) {
  return testing::scriptedPlan(std::move(actions));
}

class KinematicRobot : public ::testing::TestWithParam<tt::RobotType> {};

TEST_P(KinematicRobot, ExecutesTheSwapSceneAccurately) {
  // scenes/swap4.json and its plan, with this robot
  const tt::Instance inst = testing::swapScene(GetParam());
  const tt::Plan plan = tt::readPlanFile(std::string(REARRANGE_SCENES) + "/swap4.plan.json");
  const SimReport r = simulatePlan(inst, plan, kinematic());
  rearrange::testing::expectExecutedAccurately(r);
  EXPECT_EQ(r.actions.size(), plan.actions.size());
  EXPECT_EQ(r.robot_dynamics, RobotDynamics::kKinematic);
}

TEST_P(KinematicRobot, ExecutesAGeneratedTrlbPlanAccurately) {
  const regression::RegressionScene scene{GetParam(), 10, 0.3, 2};
  const tt::Instance inst = scene.instance();
  const tt::Plan plan = scene.trlbPlan(inst);
  ASSERT_EQ(plan.status, tt::SolveStatus::kSolved);
  const SimReport r = simulatePlan(inst, plan, kinematic());
  rearrange::testing::expectExecutedAccurately(r);
  ASSERT_EQ(r.actions.size(), plan.actions.size());
  for (const ActionResult& a : r.actions) EXPECT_TRUE(a.completed) << "action " << a.index;
}

TEST_P(KinematicRobot, SecondRunGivesAByteIdenticalReportThatNamesTheDynamics) {
  const tt::Instance inst = testing::swapScene(GetParam());
  const tt::Plan plan = planOf(testing::swapScenePlan());
  Json a = reportToJson(simulatePlan(inst, plan, kinematic()));
  Json b = reportToJson(simulatePlan(inst, plan, kinematic()));
  a.erase("wall_time_s");
  b.erase("wall_time_s");
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_EQ(a.value("robot_dynamics", ""), "kinematic");
}

INSTANTIATE_TEST_SUITE_P(Robots, KinematicRobot,
                         ::testing::Values(tt::RobotType::kStationary, tt::RobotType::kMobile),
                         [](const ::testing::TestParamInfo<tt::RobotType>& info) {
                           return std::string(tt::robotTypeName(info.param));
                         });

TEST(KinematicRobot, TheDefaultReportHasNoDynamicsField) {
  const Json j =
      reportToJson(simulatePlan(testing::swapScene(), planOf({testing::swapScenePlan()[0]})));
  EXPECT_FALSE(j.contains("robot_dynamics"));
}

// The episode failed, its first failure a collision of action 0 whose message has `said`.
void expectFirstFailureIsACollision(const SimReport& r, const std::string& said) {
  EXPECT_FALSE(r.success);
  ASSERT_FALSE(r.failures.empty());
  EXPECT_EQ(r.failures[0].action, 0);
  EXPECT_EQ(r.failures[0].kind, FailureKind::kCollision);
  EXPECT_NE(r.failures[0].message.find(said), std::string::npos) << r.failures[0].message;
}

// As the multibody's base does (SimExecution), the kinematic base does not stop at the table's
// edge when its clearance (0.06 m) is below its half width (0.07 m): the contact is reported.
TEST(KinematicRobot, ABaseDrivenIntoTheTableIsACollision) {
  SimConfig cfg = kinematic();
  cfg.mobile.clearance = 0.06;
  expectFirstFailureIsACollision(simulatePlan(testing::swapScene(tt::RobotType::kMobile),
                                              planOf({{1, {0.7, 0.5}, {0.7, 0.8}}}), cfg),
                                 "touched the table");
}

// The safe height below the disks' tops: on its way from home to object 3 the empty cup sweeps
// through object 2 at half its height, pushes it away with infinite mass, and that is a
// collision of the action.
TEST(KinematicRobot, AnArmDrivenThroughADiskIsACollisionAndDisturbsIt) {
  SimConfig cfg = kinematic();
  cfg.clearance = -1.5 * cfg.disk_height;  // tool at half a disk's height while travelling
  const SimReport r =
      simulatePlan(testing::swapScene(), planOf({{3, {0.5, 0.8}, {0.2, 0.2}}}), cfg);
  expectFirstFailureIsACollision(r, "the robot (");
  EXPECT_NE(r.failures[0].message.find("touched object 2"), std::string::npos)
      << r.failures[0].message;
  EXPECT_TRUE(r.objects[2].disturbed);
}

// object 1 put down on object 2
TEST(KinematicRobot, PlaceOntoAnotherObjectIsACollision) {
  const SimReport r =
      simulatePlan(testing::swapScene(), planOf({{1, {0.7, 0.5}, {0.52, 0.2}}}), kinematic());
  expectFirstFailureIsACollision(r, "held object 1 touched object 2");
  EXPECT_TRUE(r.objects[2].disturbed);
}

TEST(KinematicRobot, TheLatticeExecutorRunsTheFig3PlanWithIt) {
  const lattice::Instance inst =
      lattice::readInstanceFile(std::string(REARRANGE_SCENES) + "/lattice/fig3-1x8.json");
  const lattice::Plan plan =
      lattice::readPlanFile(std::string(REARRANGE_SCENES) + "/lattice/fig3-1x8.plan.json");
  LatticeSimConfig cfg;
  cfg.world.robot_dynamics = RobotDynamics::kKinematic;
  const LatticeSimReport r = simulateLatticePlan(inst, plan, cfg);
  for (const Failure& f : r.failures) ADD_FAILURE() << f.kind << ": " << f.message;
  EXPECT_TRUE(r.success);
  EXPECT_LT(r.max_position_error_mm, 1.0);
  Json a = latticeReportToJson(r);
  Json b = latticeReportToJson(simulateLatticePlan(inst, plan, cfg));
  a.erase("wall_time_s");
  b.erase("wall_time_s");
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_EQ(a.value("robot_dynamics", ""), "kinematic");
}

TEST(KinematicRobot, DynamicsNamesRoundTripAndOthersAreRefusedByField) {
  for (RobotDynamics d : {RobotDynamics::kMultibody, RobotDynamics::kKinematic})
    EXPECT_EQ(robotDynamicsFromName(robotDynamicsName(d), "f"), d);
  try {
    robotDynamicsFromName("rigid", "robot_dynamics");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robot_dynamics: must be multibody or kinematic"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace rearrange::sim
