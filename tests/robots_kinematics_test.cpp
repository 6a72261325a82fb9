// Robot models: URDF import, forward kinematics against hand values, IK round trips, and
// reachability of the whole default table for both robots.
#include <cmath>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "rearrange/robots/ik.h"
#include "rearrange/robots/mesh.h"
#include "rearrange/robots/presets.h"
#include "rearrange/robots/stand_reach.h"
#include "rearrange/robots/urdf.h"
#include "rearrange/sim/base_path.h"
#include "rearrange/sim/executor.h"

namespace rearrange::robots {
namespace {

const Vector3d kDown(0, 0, -1);

// uniform in [lo, hi) from our own arithmetic (std distributions differ between libraries)
double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

TEST(Kr5Model, ImportsTheChainWithLimitsAndMeshes) {
  const RobotModel arm = kr5Arm();
  ASSERT_EQ(arm.dof(), 6);
  EXPECT_EQ(arm.joints[0].name, "shoulder_yaw");
  EXPECT_EQ(arm.joints[5].name, "wrist_roll");
  EXPECT_NEAR(arm.joints[1].lower, -1.745329252, 1e-12);
  EXPECT_NEAR(arm.joints[2].upper, 0.959931089, 1e-12);
  EXPECT_EQ(arm.links.size(), 7u);
  for (const Link& l : arm.links) {
    EXPECT_GT(l.inertial.mass, 0) << l.name;
    bool has_mesh = false;
    for (const Geometry& g : l.visuals)
      if (g.kind == GeometryKind::kMesh) {
        has_mesh = true;
        EXPECT_TRUE(std::filesystem::exists(g.mesh_path)) << g.mesh_path;
        EXPECT_GT(cachedMesh(g.mesh_path, g.mesh_scale).triangles.size(), 100u) << g.mesh_path;
      }
    EXPECT_TRUE(has_mesh) << l.name;
  }
}

TEST(Kr5Model, ForwardKinematicsAtZeroMatchesTheUrdfOffsets) {
  const RobotModel arm = kr5Arm();
  const Isometry3d tool = arm.toolPose(Isometry3d::Identity(), VectorXd::Zero(6));
  // sums of the joint origins along the chain, then flange 0.028 + cup 0.05 along palm x
  EXPECT_NEAR(tool.translation().x(), 0.075 + 0.106 + 0.187 + 0.052 + 0.078, 1e-6);
  EXPECT_NEAR(tool.translation().y(), 0.0735 - 0.0055 - 0.068 - 0.029 + 0.029, 1e-6);
  EXPECT_NEAR(tool.translation().z(), 0.203 + 0.13 + 0.27 + 0.09, 1e-6);
  // tool z axis along palm x
  EXPECT_NEAR(tool.linear().col(2).x(), 1.0, 1e-12);
}

TEST(Kr5Model, JacobianMatchesFiniteDifferences) {
  const RobotModel arm = kr5Arm();
  VectorXd q(6);
  q << 0.3, 0.4, 0.5, -0.2, 0.7, 0.1;
  const Jacobian j = arm.toolJacobian(Isometry3d::Identity(), q);
  for (int k = 0; k < 6; ++k) {
    VectorXd a = q, b = q;
    a[k] -= 1e-6;
    b[k] += 1e-6;
    const Vector3d d = (arm.toolPose(Isometry3d::Identity(), b).translation() -
                        arm.toolPose(Isometry3d::Identity(), a).translation()) / 2e-6;
    EXPECT_LT((d - j.block<3, 1>(0, k)).norm(), 1e-6) << "joint " << k;
  }
}

TEST(Kr5Ik, RoundTripsFromRandomPosturesWithTheCupDown) {
  const RobotModel arm = kr5Arm();
  const Isometry3d base = stationaryBasePose(0.4);
  std::mt19937_64 rng(7);
  int solved = 0, trials = 0;
  for (int t = 0; t < 300; ++t) {
    // a random reachable target: random tool-down posture near the table
    const Vector3d p(uniform(rng, 0.0, 0.4), uniform(rng, 0.0, 0.4), uniform(rng, 0.01, 0.12));
    const Vector3d local = base.inverse() * p;
    IkOptions o;
    o.restarts = kr5IkStarts(std::atan2(local.y(), local.x()));
    const IkResult r = solveIk(arm, base, p, kDown, kr5Home(0.0), o);
    ++trials;
    if (!r.ok) continue;
    ++solved;
    const Isometry3d tool = arm.toolPose(base, r.q);
    EXPECT_LT((tool.translation() - p).norm(), 1e-6);
    EXPECT_GT(tool.linear().col(2).dot(kDown), std::cos(1e-4));
    EXPECT_TRUE(arm.withinLimits(r.q));
    // round trip: IK of the FK of the solution from a perturbed warm start lands on it again
    VectorXd seed = r.q;
    for (int k = 0; k < 6; ++k) seed[k] += uniform(rng, -0.05, 0.05);
    const IkResult again = solveIk(arm, base, tool.translation(), kDown, seed, o);
    ASSERT_TRUE(again.ok);
    EXPECT_LT((arm.toolPose(base, again.q).translation() - tool.translation()).norm(), 1e-6);
  }
  EXPECT_EQ(solved, trials);
}

TEST(Kr5Ik, ReportsAFarPointAsNotSolved) {
  const RobotModel arm = kr5Arm();
  const Isometry3d base = stationaryBasePose(0.4);
  IkOptions o;
  o.restarts = kr5IkStarts(M_PI / 2);
  const IkResult r = solveIk(arm, base, Vector3d(0.2, 1.5, 0.05), kDown, kr5Home(M_PI / 2), o);
  EXPECT_FALSE(r.ok);
  EXPECT_GT(r.position_error, 0.5);
  EXPECT_TRUE(arm.withinLimits(r.q));
}

// Heights the executor puts the tool at on the default table: disk tops, safe height, and
// 3 mm below the top (the end of the grasp search).
std::vector<double> executorHeights() {
  const sim::SimConfig cfg;
  const double s = cfg.world_scale;
  return {cfg.disk_height * s - 0.003, cfg.disk_height * s, (2 * cfg.disk_height + cfg.clearance) * s};
}

TEST(Reachability, StationaryArmReachesEveryPointOfTheDefaultTable) {
  const sim::SimConfig cfg;
  const double side = 1.0 * cfg.world_scale;
  const RobotModel arm = kr5Arm();
  const Isometry3d base = stationaryBasePose(side, cfg.mount);
  int failures = 0;
  for (double z : executorHeights()) {
    VectorXd warm = kr5Home(0.0);
    for (int i = 0; i <= 50; ++i)
      for (int j = 0; j <= 50; ++j) {
        const Vector3d p(side * i / 50, side * j / 50, z);  // 2 cm grid of the instance
        const Vector3d local = base.inverse() * p;
        IkOptions o;
        o.restarts = kr5IkStarts(std::atan2(local.y(), local.x()));
        const IkResult r = solveIk(arm, base, p, kDown, warm, o);
        if (r.ok) warm = r.q;
        if (!r.ok && ++failures < 5) ADD_FAILURE() << "unreachable: " << p.transpose();
      }
  }
  EXPECT_EQ(failures, 0);
}

TEST(Reachability, MobileArmReachesEveryPointFromItsPerimeterStop) {
  const sim::SimConfig cfg;
  const double side = 1.0 * cfg.world_scale;
  const tabletop::Table table{side, side};
  const RobotModel robot = mobileManipulator(cfg.mobile);
  int failures = 0;
  for (double z : executorHeights())
    for (int i = 0; i <= 25; ++i)
      for (int j = 0; j <= 25; ++j) {
        const Vector3d p(side * i / 25, side * j / 25, z);
        const sim::BasePose stop = sim::baseStop(table, p.head<2>(), cfg.mobile.clearance);
        VectorXd seed = VectorXd::Zero(robot.dof());
        seed.head(3) << stop.x, stop.y, stop.yaw;
        const Eigen::Vector2d rel = p.head<2>() - Eigen::Vector2d(stop.x, stop.y);
        const double yaw = std::atan2(rel.y(), rel.x()) - stop.yaw;
        seed.tail(6) = kr5Home(yaw);
        IkOptions o;
        o.first_joint = kMobileBaseJoints;
        for (const VectorXd& arm : kr5IkStarts(yaw)) {
          VectorXd start = seed;
          start.tail(6) = arm;
          o.restarts.push_back(start);
        }
        const IkResult r = solveIk(robot, Isometry3d::Identity(), p, kDown, seed, o);
        if (!r.ok && ++failures < 5) ADD_FAILURE() << "unreachable: " << p.transpose();
        if (r.ok) {
          EXPECT_EQ(r.q.head(3), seed.head(3));  // the base is held
        }
      }
  EXPECT_EQ(failures, 0);
}

// The reach the simulator scales instances with robot.reach to (issue 16): IK solves every probe
// point within it of a stand, with the margin the header states, at the executor's clearance;
// the executor's tool heights at that scale for reach 0.6 lie within the probed band.
TEST(StandReach, MobileKr5ReachesTheStatedRadiusFromAStand) {
  const sim::SimConfig cfg;
  const StandReachProbe probe;
  EXPECT_EQ(probe.clearance, cfg.mobile.clearance);
  EXPECT_EQ(cfg.stand_reach, kMobileKr5StandReach);
  const double measured = measureStandReach(mobileKr5Rig(cfg.mobile, cfg.cup), probe);
  RecordProperty("measured_reach_m", std::to_string(measured));
  EXPECT_GE(measured, kMobileKr5StandReach + 0.08);
  EXPECT_LT(measured, probe.max_radius);  // the probe found the edge of the workspace
  const double s = kMobileKr5StandReach / 0.6;
  EXPECT_GE(cfg.disk_height * s - 0.003, probe.z_low);
  EXPECT_LE((2 * cfg.disk_height + cfg.clearance) * s, probe.z_high);
  // a stand the arm cannot reach from: the base too far from the table
  StandReachProbe far = probe;
  far.clearance = 0.8;
  EXPECT_EQ(measureStandReach(mobileKr5Rig(cfg.mobile, cfg.cup), far), 0);
  EXPECT_THROW(measureStandReach(stationaryKr5Rig(0.4)), std::invalid_argument);
}

// The executor solves a straight tool path waypoint by waypoint (5 mm apart), each from the
// last, and refuses a waypoint that moves a joint more than 0.5 rad (an IK branch change; sim/
// episode_core.h). Within the verified reach the probe's points are joined that way: straight
// lines between points of the half disc of radius kMobileKr5StandReach, at the lowest, middle
// and highest probe heights, stay on one branch with steps far below that limit (#16: the
// reach figure holds for paths, not only for points).
TEST(StandReach, StraightPathsWithinTheStatedRadiusStayOnOneIkBranch) {
  const sim::SimConfig cfg;
  const Rig rig = mobileKr5Rig(cfg.mobile, cfg.cup);
  const StandReachProbe probe;
  VectorXd seed = rig.home;
  seed[0] = 0;
  seed[1] = -probe.clearance;
  seed[2] = M_PI / 2;
  const auto point = [&](int k, double z) {
    const double r = kMobileKr5StandReach * std::sqrt(((k * 7) % 15 + 0.5) / 15.0);
    const double t = M_PI * ((k * 11) % 13 + 0.5) / 13.0;
    return Vector3d(r * std::cos(t), r * std::sin(t), z);
  };
  double largest = 0;
  for (double z : {probe.z_low, (probe.z_low + probe.z_high) / 2, probe.z_high})
    for (int i = 0; i < 15; ++i)
      for (int j = 0; j < 15; ++j) {
        const Vector3d a = point(i, z), b = point(j + 15, z);
        const IkResult start = solveToolDown(rig, rig.model, a, seed);
        ASSERT_TRUE(start.ok) << a.transpose();
        VectorXd q = start.q;
        const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.005)));
        for (int k = 1; k <= n; ++k) {
          const IkResult r =
              solveToolDown(rig, rig.model, a + (b - a) * (static_cast<double>(k) / n), q);
          ASSERT_TRUE(r.ok) << a.transpose() << " to " << b.transpose() << " at " << k << " of "
                            << n;
          largest = std::max(largest, (r.q - q).cwiseAbs().maxCoeff());
          q = r.q;
        }
      }
  RecordProperty("largest_waypoint_step_rad", std::to_string(largest));
  EXPECT_LT(largest, 0.1);
}

TEST(MobileModel, BaseJointsThenTheArm) {
  const RobotModel m = mobileManipulator();
  ASSERT_EQ(m.dof(), 9);
  EXPECT_EQ(m.joints[0].name, "base_x");
  EXPECT_EQ(m.joints[2].name, "base_yaw");
  EXPECT_FALSE(m.joints[2].limited);
  EXPECT_EQ(m.joints[3].name, "shoulder_yaw");
  // the base pose moves the tool rigidly
  VectorXd q = VectorXd::Zero(9);
  q.tail(6) = kr5Home(0.0);
  const Isometry3d t0 = m.toolPose(Isometry3d::Identity(), q);
  q.head(3) << 0.3, -0.1, M_PI / 2;
  const Isometry3d t1 = m.toolPose(Isometry3d::Identity(), q);
  const Vector3d expected = Vector3d(0.3, -0.1, 0) + Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()) * t0.translation();
  EXPECT_LT((t1.translation() - expected).norm(), 1e-12);
}

TEST(Urdf, MissingLinkIsAnError) {
  EXPECT_THROW(loadUrdf(modelDirectory() + "/kr5/kr5_sixx_r650.urdf", "base_link", "no_such_link"),
               std::runtime_error);
  EXPECT_THROW(loadUrdf("/nonexistent.urdf", "a", "b"), std::runtime_error);
}

}  // namespace
}  // namespace rearrange::robots
