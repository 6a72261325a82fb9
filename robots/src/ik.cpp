#include "rearrange/robots/ik.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace rearrange::robots {
namespace {

struct Error {
  Eigen::Matrix<double, 6, 1> e;
  double position = 0, axis = 0;
};

Error taskError(const Isometry3d& tool, const Vector3d& position, const Vector3d& axis) {
  Error out;
  const Vector3d z = tool.linear().col(2);
  out.e.head<3>() = position - tool.translation();
  // rotation that turns z onto the wanted axis (small-angle: z x axis)
  const Vector3d w = z.cross(axis);
  const double angle = std::atan2(w.norm(), z.dot(axis));
  out.e.tail<3>() = w.norm() > 1e-15 ? Vector3d(w.normalized() * angle) : Vector3d(Vector3d::Zero());
  if (z.dot(axis) < 0 && w.norm() <= 1e-15) out.e.tail<3>() = tool.linear().col(0) * M_PI;  // opposite
  out.position = out.e.head<3>().norm();
  out.axis = angle;
  return out;
}

// One damped-least-squares descent from q.
IkResult descend(const RobotModel& model, const Isometry3d& base, const Vector3d& position,
                 const Vector3d& axis, VectorXd q, const IkOptions& o) {
  IkResult r;
  const int n = model.dof();
  const int free = n - o.first_joint;
  q = model.clampToLimits(q);
  for (int it = 0;; ++it) {
    const Isometry3d tool = model.toolPose(base, q);
    const Error err = taskError(tool, position, axis);
    r.q = q;
    r.position_error = err.position;
    r.axis_error = err.axis;
    r.iterations = it;
    if (err.position <= o.position_tolerance && err.axis <= o.axis_tolerance) {
      r.ok = true;
      return r;
    }
    if (it >= o.max_iterations) return r;
    Jacobian jac = model.toolJacobian(base, q).rightCols(free);
    // rotation about the tool axis is free: drop it from the angular rows
    const Vector3d z = tool.linear().col(2);
    jac.bottomRows<3>() -= z * (z.transpose() * jac.bottomRows<3>());
    const Eigen::Matrix<double, 6, 6> jjt =
        jac * jac.transpose() + o.damping * o.damping * Eigen::Matrix<double, 6, 6>::Identity();
    VectorXd dq = jac.transpose() * jjt.ldlt().solve(err.e);
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > o.max_step) dq *= o.max_step / largest;
    q.tail(free) += dq;
    q = model.clampToLimits(q);
  }
}

}  // namespace

IkResult solveIk(const RobotModel& model, const Isometry3d& base, const Vector3d& position,
                 const Vector3d& axis, const VectorXd& seed, const IkOptions& options) {
  IkResult best;
  int iterations = 0, starts = 0;
  auto attempt = [&](const VectorXd& start) {
    IkResult r = descend(model, base, position, axis, start, options);
    iterations += r.iterations;
    ++starts;
    const bool better = best.q.size() == 0 || (r.ok && !best.ok) ||
                        (r.ok == best.ok && r.position_error + 0.1 * r.axis_error <
                                                best.position_error + 0.1 * best.axis_error);
    if (better) best = r;
    return r.ok;
  };
  if (!attempt(seed)) {
    for (const VectorXd& restart : options.restarts) {
      VectorXd start = restart;
      // restarts set only the free joints; held joints keep the seed's values
      start.head(options.first_joint) = seed.head(options.first_joint);
      if (attempt(start)) break;
    }
  }
  best.iterations = iterations;
  best.starts = starts;
  return best;
}

}  // namespace rearrange::robots
