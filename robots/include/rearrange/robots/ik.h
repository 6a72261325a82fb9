#pragma once
// Inverse kinematics of the tool point with a prescribed tool axis (position + pointing: five
// constraints; rotation about the tool axis is free, as suits a suction cup on disks). Damped
// least squares with Eigen: lambda = 0.01, step clamp 0.2 rad, joint-limit clamp, warm start from
// the caller's seed, then deterministic restarts from the model's canonical postures.
#include <vector>

#include "rearrange/robots/model.h"

namespace rearrange::robots {

struct IkOptions {
  double damping = 0.01;          // lambda of (J J^T + lambda^2 I)
  double max_step = 0.2;          // [rad] or [m], largest joint change per iteration
  double position_tolerance = 1e-6;  // [m]
  double axis_tolerance = 1e-5;      // [rad] between tool axis and the wanted axis
  int max_iterations = 150;          // per start
  int first_joint = 0;               // joints before it are held (e.g. a mobile base)
  // further starts tried in order when the seed does not converge
  std::vector<VectorXd> restarts;
};

struct IkResult {
  bool ok = false;
  VectorXd q;                  // best found (within limits) even when !ok
  double position_error = 0;   // [m]
  double axis_error = 0;       // [rad]
  int iterations = 0;          // over all starts
  int starts = 0;
};

// Tool point at `position` with its z axis along `axis` (unit), world frame.
IkResult solveIk(const RobotModel& model, const Isometry3d& base, const Vector3d& position,
                 const Vector3d& axis, const VectorXd& seed, const IkOptions& options = {});

}  // namespace rearrange::robots
