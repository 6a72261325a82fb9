#include "rearrange/sim/trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rearrange::sim {

JointTrajectory::JointTrajectory(std::vector<Eigen::VectorXd> waypoints, const TrajectoryLimits& limits,
                                 const std::vector<Eigen::Vector3d>& tool_points)
    : waypoints_(std::move(waypoints)) {
  if (waypoints_.empty()) throw std::invalid_argument("JointTrajectory: no waypoints");
  if (!tool_points.empty() && tool_points.size() != waypoints_.size())
    throw std::invalid_argument("JointTrajectory: one tool point per waypoint");
  tau_.assign(waypoints_.size(), 0.0);
  // peak speeds at full path rate, per joint and of the tool
  Eigen::VectorXd peak = Eigen::VectorXd::Zero(waypoints_.front().size());
  double tool_peak = 0;
  for (std::size_t k = 1; k < waypoints_.size(); ++k) {
    const Eigen::VectorXd dq = (waypoints_[k] - waypoints_[k - 1]).cwiseAbs();
    double t = dq.cwiseQuotient(limits.max_velocity).maxCoeff();
    const double dx = tool_points.empty() ? 0.0 : (tool_points[k] - tool_points[k - 1]).norm();
    if (limits.max_tool_speed > 0) t = std::max(t, dx / limits.max_tool_speed);
    tau_[k] = tau_[k - 1] + t;
    if (t > 0) {
      peak = peak.cwiseMax(dq / t);
      tool_peak = std::max(tool_peak, dx / t);
    }
  }
  total_tau_ = tau_.back();
  // the path parameter's acceleration keeps every joint (and the tool) within its limit
  accel_ = 1e3;
  for (Eigen::Index j = 0; j < peak.size(); ++j)
    if (peak[j] > 0) accel_ = std::min(accel_, limits.max_acceleration[j] / peak[j]);
  if (limits.max_tool_acceleration > 0 && tool_peak > 0)
    accel_ = std::min(accel_, limits.max_tool_acceleration / tool_peak);
  if (total_tau_ <= 0) {
    duration_ = 0;
    return;
  }
  // trapezoid (or triangle when the path is short) in the path parameter
  ramp_ = 1.0 / accel_;
  if (total_tau_ < ramp_) {
    ramp_ = std::sqrt(total_tau_ / accel_);
    duration_ = 2 * ramp_;
  } else {
    duration_ = total_tau_ + ramp_;
  }
}

void JointTrajectory::profile(double t, double& tau, double& rate) const {
  t = std::clamp(t, 0.0, duration_);
  const double peak = accel_ * ramp_;  // 1 for a trapezoid
  if (t < ramp_) {
    tau = 0.5 * accel_ * t * t;
    rate = accel_ * t;
  } else if (t <= duration_ - ramp_) {
    tau = 0.5 * accel_ * ramp_ * ramp_ + peak * (t - ramp_);
    rate = peak;
  } else {
    const double left = duration_ - t;
    tau = total_tau_ - 0.5 * accel_ * left * left;
    rate = accel_ * left;
  }
  tau = std::clamp(tau, 0.0, total_tau_);
}

void JointTrajectory::sample(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd) const {
  if (waypoints_.size() == 1 || total_tau_ <= 0) {
    q = waypoints_.back();
    qd = Eigen::VectorXd::Zero(q.size());
    return;
  }
  double tau = 0, rate = 0;
  profile(t, tau, rate);
  // segment holding tau
  const auto it = std::upper_bound(tau_.begin(), tau_.end(), tau);
  std::size_t k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - tau_.begin()));
  k = std::min(k, waypoints_.size() - 1);
  const double span = tau_[k] - tau_[k - 1];
  const Eigen::VectorXd dq = waypoints_[k] - waypoints_[k - 1];
  if (span <= 0) {
    q = waypoints_[k];
    qd = Eigen::VectorXd::Zero(q.size());
    return;
  }
  const double u = (tau - tau_[k - 1]) / span;
  q = waypoints_[k - 1] + u * dq;
  qd = dq * (rate / span);
}

}  // namespace rearrange::sim
