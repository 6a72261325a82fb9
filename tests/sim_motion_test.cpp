// Trajectory timing, the mobile base's perimeter path, and Bullet's multibody against our
// forward kinematics.
#include <cmath>

#include <gtest/gtest.h>

#include "rearrange/robots/ik.h"
#include "rearrange/robots/presets.h"
#include "rearrange/sim/base_path.h"
#include "rearrange/sim/trajectory.h"
#include "rearrange/sim/world.h"
#include "rearrange/tabletop/cost.h"

namespace rearrange::sim {
namespace {

using Eigen::VectorXd;

TEST(JointTrajectory, StartsAndEndsAtRestWithinLimits) {
  std::vector<VectorXd> wp;
  for (int k = 0; k <= 10; ++k) wp.push_back(VectorXd::Constant(2, 0.1 * k) + VectorXd::Unit(2, 1) * 0.05 * k);
  TrajectoryLimits lim;
  lim.max_velocity = Eigen::Vector2d(0.5, 1.0);
  lim.max_acceleration = Eigen::Vector2d(2.0, 2.0);
  const JointTrajectory t(wp, lim);
  VectorXd q, qd, prev_qd;
  t.sample(0, q, qd);
  EXPECT_LT((q - wp.front()).norm(), 1e-12);
  EXPECT_LT(qd.norm(), 1e-12);
  t.sample(t.duration(), q, qd);
  EXPECT_LT((q - wp.back()).norm(), 1e-12);
  EXPECT_LT(qd.norm(), 1e-12);
  const double dt = 1e-3;
  t.sample(0, q, prev_qd);
  for (double s = dt; s <= t.duration(); s += dt) {
    t.sample(s, q, qd);
    EXPECT_LE(std::abs(qd[0]), 0.5 + 1e-9);
    EXPECT_LE(std::abs(qd[1]), 1.0 + 1e-9);
    EXPECT_LE(((qd - prev_qd) / dt).cwiseAbs().maxCoeff(), 2.0 + 1e-6);
    prev_qd = qd;
  }
  // 1 rad for joint 0 at 0.5 rad/s, plus the ramp that joint 1 (peak 0.75 rad/s, 2 rad/s^2) needs
  EXPECT_NEAR(t.duration(), 2.0 + 0.75 / 2.0, 1e-9);
}

TEST(BasePath, StopsAtTheClosestPerimeterPointFacingTheTable) {
  const tabletop::Table table{0.4, 0.4};
  const BasePose s = baseStop(table, {0.3, 0.1}, 0.09);  // bottom side is closest
  EXPECT_NEAR(s.x, 0.3, 1e-12);
  EXPECT_NEAR(s.y, -0.09, 1e-12);
  EXPECT_NEAR(s.yaw, M_PI / 2, 1e-12);
  const BasePose r = baseStop(table, {0.35, 0.2}, 0.09);  // right side
  EXPECT_NEAR(r.x, 0.49, 1e-12);
  EXPECT_NEAR(r.y, 0.2, 1e-12);
  EXPECT_NEAR(std::abs(r.yaw), M_PI, 1e-12);
}

double pathLength(const std::vector<BasePose>& p) {
  double len = 0;
  for (std::size_t k = 1; k < p.size(); ++k) len += std::hypot(p[k].x - p[k - 1].x, p[k].y - p[k - 1].y);
  return len;
}

TEST(BasePath, FollowsThePerimeterTheShorterWayWithRoundedCorners) {
  const tabletop::Table table{0.4, 0.4};
  const double c = 0.09;
  // bottom -> right: one corner, counter-clockwise
  {
    const tabletop::Vec2 a{0.3, 0.05}, b{0.35, 0.3};
    const auto path = basePath(table, a, b, c, 0.005, M_PI / 2);
    const BasePose end = baseStop(table, b, c);
    EXPECT_NEAR(path.back().x, end.x, 1e-12);
    EXPECT_NEAR(path.back().y, end.y, 1e-12);
    EXPECT_NEAR(path.back().yaw, M_PI, 1e-12);  // continuous: pi/2 + a quarter turn
    EXPECT_NEAR(pathLength(path), tabletop::perimeterDistance(table, a, b) + M_PI / 2 * c, 1e-4);
    // never closer to the table than the clearance
    for (const BasePose& p : path) {
      const double dx = std::max({0.0 - p.x, 0.0, p.x - 0.4}), dy = std::max({0.0 - p.y, 0.0, p.y - 0.4});
      EXPECT_NEAR(std::hypot(dx, dy), c, 1e-9);
    }
  }
  // bottom -> left: clockwise, yaw turns the other way
  {
    const tabletop::Vec2 a{0.1, 0.05}, b{0.05, 0.3};
    const auto path = basePath(table, a, b, c, 0.005, M_PI / 2 + 2 * M_PI);
    EXPECT_NEAR(path.back().yaw, 2 * M_PI, 1e-12);
    EXPECT_NEAR(pathLength(path), tabletop::perimeterDistance(table, a, b) + M_PI / 2 * c, 1e-4);
  }
  // same side: a straight line
  {
    const auto path = basePath(table, {0.1, 0.05}, {0.3, 0.05}, c, 0.005, M_PI / 2);
    EXPECT_NEAR(pathLength(path), 0.2, 1e-12);
  }
}

TEST(World, BulletLinkFramesAgreeWithForwardKinematics) {
  const robots::RobotModel arm = robots::kr5Arm();
  const Eigen::Isometry3d base = robots::stationaryBasePose(0.4);
  VectorXd q(6);
  q << 0.4, 0.5, 0.3, 0.2, 0.6, -0.3;
  WorldDef def;
  World w(def, {}, arm, base, q);
  EXPECT_LT((w.jointPositions() - q).norm(), 1e-12);
  // hold the posture: motors keep it against gravity within a tenth of a millimetre
  for (int k = 0; k < 240; ++k) {
    w.setJointTargets(q, VectorXd::Zero(6));
    w.step();
  }
  EXPECT_LT((w.toolPose().translation() - arm.toolPose(base, q).translation()).norm(), 1e-4);
}

TEST(World, DisksRestOnTheTableAndTheCupHoldsOne) {
  const robots::RobotModel arm = robots::kr5Arm();
  const Eigen::Isometry3d base = robots::stationaryBasePose(0.4);
  WorldDef def;
  World w(def, {{0.024, {0.1, 0.1}}, {0.024, {0.3, 0.3}}}, arm, base, robots::kr5Home(0.0));
  for (int k = 0; k < 480; ++k) w.step();
  EXPECT_NEAR(w.diskPose(0).translation().z(), def.disk_height / 2, 1e-3);
  EXPECT_LT((w.diskPose(1).translation().head<2>() - Eigen::Vector2d(0.3, 0.3)).norm(), 1e-4);
  EXPECT_EQ(w.held(), -1);
  w.attach(0);
  EXPECT_EQ(w.held(), 0);
  w.release();
  EXPECT_EQ(w.held(), -1);
}

// KR5 posture with the cup pointing down at `p` (stationary mount on the 0.4 m table).
VectorXd postureAt(const robots::RobotModel& arm, const Eigen::Isometry3d& base, const Eigen::Vector3d& p) {
  robots::IkOptions o;
  o.restarts = robots::kr5IkStarts(0.0);
  const robots::IkResult r = robots::solveIk(arm, base, p, Eigen::Vector3d(0, 0, -1), robots::kr5Home(0.0), o);
  EXPECT_TRUE(r.ok);
  return r.q;
}

// Joint targets moved linearly from a to b over `steps` steps, then held as long again.
void moveArm(World& w, const VectorXd& a, const VectorXd& b, int steps) {
  for (int k = 1; k <= 2 * steps; ++k) {
    const double u = std::min(1.0, static_cast<double>(k) / steps);
    w.setJointTargets(a + u * (b - a), k <= steps ? VectorXd((b - a) / (steps * w.definition().time_step))
                                                  : VectorXd(VectorXd::Zero(a.size())));
    w.step();
  }
}

TEST(World, TheCupHoldsADiskWhereItWasAttached) {
  const robots::RobotModel arm = robots::kr5Arm();
  const Eigen::Isometry3d base = robots::stationaryBasePose(0.4);
  WorldDef def;
  const VectorXd touch = postureAt(arm, base, {0.2, 0.2, def.disk_height});
  World w(def, {{0.024, {0.2, 0.2}}}, arm, base, touch);
  for (int k = 0; k < 240; ++k) w.step();
  const Eigen::Vector3d in_tool = w.toolPose().inverse() * w.diskPose(0).translation();
  w.attach(0);
  // Bullet's constraint rows miss a rigid body's gravity impulse: without the weight handed to
  // the tool link the disk hung g dt^2 / erp = 0.85 mm low, pulled into the table here
  moveArm(w, touch, touch, 60);
  EXPECT_LT((w.toolPose().inverse() * w.diskPose(0).translation() - in_tool).norm(), 2e-5);
  const VectorXd lifted = postureAt(arm, base, {0.2, 0.2, 0.06});
  moveArm(w, touch, lifted, 240);
  EXPECT_LT((w.toolPose().inverse() * w.diskPose(0).translation() - in_tool).norm(), 5e-5);
  EXPECT_GT(w.diskPose(0).linear()(2, 2), 0.99999);  // not tipped
  w.release();
  moveArm(w, lifted, lifted, 240);
  EXPECT_NEAR(w.diskPose(0).translation().z(), def.disk_height / 2, 1e-4);  // fell back down
}

TEST(World, RestingDisksSleepUntilTheArmComesClose) {
  const robots::RobotModel arm = robots::kr5Arm();
  const Eigen::Isometry3d base = robots::stationaryBasePose(0.4);
  WorldDef def;
  const VectorXd high = postureAt(arm, base, {0.2, 0.2, 0.08});
  // 0 and 1 a millimetre apart, 2 far from both
  World w(def, {{0.024, {0.2, 0.2}}, {0.024, {0.249, 0.2}}, {0.024, {0.05, 0.35}}}, arm, base, high);
  moveArm(w, high, high, 360);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(w.diskSleeping(i)) << "disk " << i;
  // the cup coming down to disk 0's top wakes it and its neighbour, not the far one
  moveArm(w, high, postureAt(arm, base, {0.2, 0.2, def.disk_height + 0.001}), 120);
  EXPECT_FALSE(w.diskSleeping(0));
  EXPECT_FALSE(w.diskSleeping(1));
  EXPECT_TRUE(w.diskSleeping(2));
  EXPECT_LT((w.diskPose(0).translation().head<2>() - Eigen::Vector2d(0.2, 0.2)).norm(), 1e-4);
}

}  // namespace
}  // namespace rearrange::sim
