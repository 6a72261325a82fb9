// Trajectory timing, the mobile base's perimeter path, and Bullet's multibody against our
// forward kinematics.
#include <cmath>

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace rearrange::sim
