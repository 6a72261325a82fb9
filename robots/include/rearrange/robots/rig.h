#pragma once
// A robot as an executor drives it: the model, where it stands, its home posture, where its arm
// begins, which link holds objects, and the starts IK tries for the arm. Presets build the
// testbed's robots; neither executor names an arm, so a new arm or mount is one new preset.
#include <functional>
#include <string>
#include <vector>

#include "rearrange/robots/ik.h"
#include "rearrange/robots/model.h"
#include "rearrange/robots/presets.h"

namespace rearrange::robots {

struct Rig {
  RobotModel model;
  Isometry3d base = Isometry3d::Identity();  // the model's root in the world
  VectorXd home;              // a resting posture, model.dof() entries (mobile: base joints zero)
  int first_arm_joint = 0;    // joints before it drive a mobile base
  int arm_joints = 0;         // the arm's joints, from first_arm_joint on
  int tool_link = -1;         // the link whose tip is the tool point and holds objects
  // IK starts for the arm's joints towards a target seen at `yaw` about the arm's first axis
  std::function<std::vector<VectorXd>(double yaw)> arm_ik_starts;

  bool mobile() const { return first_arm_joint > 0; }
};

// The KR5 with a suction cup on a pedestal beside the table's y = 0 edge (presets.h).
Rig stationaryKr5Rig(double table_width, const StationaryMount& mount = {}, const SuctionCup& cup = {});
// The KR5 with a suction cup on the mobile base (presets.h).
Rig mobileKr5Rig(const MobileBaseDef& base = {}, const SuctionCup& cup = {});

// Frame of the arm's first joint of `model` (the rig's or one with another tool) at posture q,
// whose z axis is the shoulder's yaw axis.
Isometry3d armFrame(const Rig& rig, const RobotModel& model, const VectorXd& q);

// IK of model's tool point at p pointing down (model: the rig's own, or the same arm with its
// tool elsewhere, with the same first joints). Joints before first_arm_joint stay at seed's;
// the seed first, then the rig's arm starts facing p.
IkResult solveToolDown(const Rig& rig, const RobotModel& model, const Vector3d& p, const VectorXd& seed);

}  // namespace rearrange::robots
