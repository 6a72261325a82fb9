#include "rearrange/sim/motion.h"

#include <cmath>

namespace rearrange::sim {

bool followTrajectory(World& world, const JointTrajectory& traj, Eigen::VectorXd& q_cmd,
                      const std::function<void()>& step_once, const std::function<bool()>& stop) {
  if (traj.empty()) return false;
  Eigen::VectorXd q, qd;
  const double dt = world.definition().time_step;
  const long steps = static_cast<long>(std::ceil(traj.duration() / dt - 1e-9));
  for (long k = 1; k <= steps; ++k) {
    traj.sample(static_cast<double>(k) * dt, q, qd);
    q_cmd = q;
    world.setJointTargets(q, qd);
    step_once();
    if (stop && stop()) return true;
  }
  traj.sample(traj.duration(), q, qd);
  q_cmd = q;
  return false;
}

void holdPosture(World& world, const Eigen::VectorXd& q_cmd, double seconds, const std::function<void()>& step_once) {
  const long steps = static_cast<long>(std::lround(seconds / world.definition().time_step));
  world.setJointTargets(q_cmd, Eigen::VectorXd::Zero(q_cmd.size()));
  for (long k = 0; k < steps; ++k) step_once();
}

void settleDisks(World& world, const Eigen::VectorXd& q_cmd, double max_seconds, const std::function<void()>& step_once,
                 const std::function<bool(std::size_t disk)>& at_rest) {
  const double dt = world.definition().time_step;
  world.setJointTargets(q_cmd, Eigen::VectorXd::Zero(q_cmd.size()));
  long calm = 0;
  const long needed = static_cast<long>(std::lround(0.25 / dt));
  const long limit = static_cast<long>(std::lround(max_seconds / dt));
  for (long k = 0; k < limit && calm < needed; ++k) {
    step_once();
    bool all = true;
    for (std::size_t i = 0; i < world.diskCount() && all; ++i) all = at_rest(i);
    calm = all ? calm + 1 : 0;
  }
}

}  // namespace rearrange::sim
