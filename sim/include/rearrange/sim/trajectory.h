#pragma once
// Joint-space trajectories through waypoints with velocity and acceleration limits.
//
// The waypoints are joined by straight joint-space segments. Each segment gets the nominal time
// its slowest joint needs at full speed, or that the tool needs at the Cartesian speed limit
// when tool positions are given, whichever is longer; a trapezoidal profile along that nominal
// time then accelerates from rest to full speed and back to rest. So every joint stays within
// its velocity limit, and within its acceleration limit inside a segment (the ramp is sized by
// the fastest joint of the path, not by the limits, so slow Cartesian moves start briskly);
// between segments the direction changes slightly (waypoints are dense along Cartesian paths).
#include <vector>

#include <Eigen/Core>

namespace rearrange::sim {

struct TrajectoryLimits {
  Eigen::VectorXd max_velocity;      // per joint
  Eigen::VectorXd max_acceleration;  // per joint
  double max_tool_speed = 0;         // [m/s]; 0: no Cartesian limit
  double max_tool_acceleration = 0;  // [m/s^2]; 0: no Cartesian limit
};

class JointTrajectory {
 public:
  JointTrajectory() = default;
  // `tool_points` (optional, one per waypoint) are the tool positions of the waypoints.
  JointTrajectory(std::vector<Eigen::VectorXd> waypoints, const TrajectoryLimits& limits,
                  const std::vector<Eigen::Vector3d>& tool_points = {});

  double duration() const { return duration_; }
  bool empty() const { return waypoints_.empty(); }
  const std::vector<Eigen::VectorXd>& waypoints() const { return waypoints_; }
  // Position and velocity at time t (clamped to [0, duration]).
  void sample(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd) const;

 private:
  std::vector<Eigen::VectorXd> waypoints_;
  std::vector<double> tau_;  // nominal time at each waypoint, tau_[0] = 0
  double total_tau_ = 0;
  double accel_ = 1;         // of the path parameter, [1/s]
  double ramp_ = 0;          // [s] time to reach full speed
  double duration_ = 0;
  // path parameter (nominal time) and its rate at time t
  void profile(double t, double& tau, double& rate) const;
};

}  // namespace rearrange::sim
