#include "rearrange/robots/rig.h"

#include <cmath>

#include "rearrange/robots/ik.h"

namespace rearrange::robots {
namespace {

Rig kr5Rig(RobotModel model, const Isometry3d& base, int first_arm_joint) {
  Rig r;
  r.model = std::move(model);
  r.base = base;
  r.first_arm_joint = first_arm_joint;
  r.arm_joints = 6;
  r.home = VectorXd::Zero(r.model.dof());
  r.home.segment(first_arm_joint, 6) = kr5Home(0.0);
  r.tool_link = static_cast<int>(r.model.links.size()) - 1;
  r.arm_ik_starts = kr5IkStarts;
  return r;
}

}  // namespace

Rig stationaryKr5Rig(double table_width, const StationaryMount& mount, const SuctionCup& cup) {
  return kr5Rig(kr5Arm(cup), stationaryBasePose(table_width, mount), 0);
}

Rig mobileKr5Rig(const MobileBaseDef& base, const SuctionCup& cup) {
  return kr5Rig(mobileManipulator(base, cup), Isometry3d::Identity(), kMobileBaseJoints);
}

Isometry3d armFrame(const Rig& rig, const RobotModel& model, const VectorXd& q) {
  const std::size_t first = static_cast<std::size_t>(rig.first_arm_joint);
  return model.linkPoses(rig.base, q)[first] * model.joints[first].origin;
}

IkResult solveToolDown(const Rig& rig, const RobotModel& model, const Vector3d& p, const VectorXd& seed) {
  const Vector3d local = armFrame(rig, model, seed).inverse() * p;
  IkOptions o;
  o.first_joint = rig.first_arm_joint;
  for (const VectorXd& arm : rig.arm_ik_starts(std::atan2(local.y(), local.x()))) {
    VectorXd start = seed;
    start.segment(rig.first_arm_joint, arm.size()) = arm;
    o.restarts.push_back(start);
  }
  return solveIk(model, rig.base, p, Vector3d(0, 0, -1), seed, o);
}

}  // namespace rearrange::robots
