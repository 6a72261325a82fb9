#pragma once
// Stepping a World along joint trajectories: the loops both executors drive their robots with.
#include <functional>

#include <Eigen/Core>

#include "rearrange/sim/trajectory.h"
#include "rearrange/sim/world.h"

namespace rearrange::sim {

// Runs traj, the joint motors tracking its samples: step_once (the caller's world.step() with
// its monitoring and observers; it may throw to abort) after each sample is set, then `stop`,
// which ends the trajectory early. q_cmd follows the commanded samples and ends at the trajectory's end when
// it ran to completion. Returns true when stopped early.
bool followTrajectory(World& world, const JointTrajectory& traj, Eigen::VectorXd& q_cmd,
                      const std::function<void()>& step_once, const std::function<bool()>& stop = {});

// Holds q_cmd (zero velocity) for `seconds` of simulated time, step_once per step.
void holdPosture(World& world, const Eigen::VectorXd& q_cmd, double seconds, const std::function<void()>& step_once);

// Holds q_cmd until at_rest(i) has held for every disk i during 0.25 s, or for at most
// max_seconds.
void settleDisks(World& world, const Eigen::VectorXd& q_cmd, double max_seconds, const std::function<void()>& step_once,
                 const std::function<bool(std::size_t disk)>& at_rest);

}  // namespace rearrange::sim
