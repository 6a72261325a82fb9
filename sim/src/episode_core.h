#pragma once
// The part of an episode both executors share (internal to sim/). The core owns the world, the
// commanded posture and the failure log; it steps the world along trajectories, monitors every
// step (divergence, held objects, collisions) and shows observers the world. An executor keeps
// only its script (which motions, in which order) and its verdict.
#include <chrono>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "rearrange/robots/rig.h"
#include "rearrange/sim/episode_def.h"
#include "rearrange/sim/failure.h"
#include "rearrange/sim/trajectory.h"
#include "rearrange/sim/world.h"

namespace rearrange::sim::detail {

// Thrown inside an episode to end the current action; the failure is already logged.
struct Abort {};

std::string fmt(double v, int precision = 4);

// A chain IK solves for: the rig's model or the same arm with its tool point elsewhere (a cup of
// the lattice tool), and how its tool points are named in failure messages.
struct IkChain {
  const robots::RobotModel* model = nullptr;
  double unit = 1.0;  // world metres per unit of the messages' lengths
  std::function<std::string(const Eigen::Vector3d& p)> name;
};

class EpisodeCore {
 public:
  EpisodeCore(const EpisodeDef& def, robots::Rig rig, std::vector<Failure>& failures);

  void buildWorld(const WorldDef& world, const std::vector<DiskDef>& disks, const Eigen::VectorXd& q0);
  World& world() { return *world_; }
  const World& world() const { return *world_; }
  const robots::Rig& rig() const { return rig_; }
  const robots::RobotModel& model() const { return rig_.model; }
  const EpisodeDef& def() const { return def_; }

  // Joint velocity and acceleration limits from the rig's URDF limits and the definition
  // (base joints at full speed and base_acceleration).
  TrajectoryLimits jointLimits(double base_acceleration) const;

  // Logs a failure of the current action; a fatal one ends the episode's actions (throws Abort).
  void fail(FailureKind kind, const std::string& message, bool fatal);

  // --- kinematics ---
  // IK of the chain's tool point at p pointing down from `seed` (the chain's joints). False with
  // kind and message on failure: unreachable when the best is more than 5 mm off, else ik_failed.
  bool solve(const IkChain& chain, const Eigen::Vector3d& p, const Eigen::VectorXd& seed, Eigen::VectorXd& q,
             FailureKind& kind, std::string& message) const;
  // A straight path of the chain's tool point from where q_cmd puts it to `to` (waypoints
  // waypoint_spacing apart), timed at `speed`. The chain's joints are q_cmd's first ones, each
  // waypoint solved from the last. An IK failure on the way, or a waypoint whose solution is
  // more than kMaxWaypointJointStep from the last in some joint (IK left the arm's branch: a
  // restart found another posture, and the arm would swing between them), is fatal
  // (ik_failed), or gives an empty trajectory when fatal_on_failure is false.
  JointTrajectory straightLine(const IkChain& chain, const Eigen::Vector3d& to, double speed,
                               bool fatal_on_failure = true);

  // [rad] the most a joint may move between waypoints of a straight path
  static constexpr double kMaxWaypointJointStep = 0.5;

  // --- stepping ---
  // Runs a trajectory; `stop` (checked after each step) ends it early: true then.
  bool follow(const JointTrajectory& traj, const std::function<bool()>& stop = {});
  void hold(double seconds);
  // Holds the measured posture: the motors' tracking lag would otherwise go on pressing.
  void freeze();
  // Holds until every object is at rest (at_rest) for 0.25 s, or settle_max_s.
  void settle(const std::function<bool(std::size_t disk)>& at_rest);
  void stepOnce();
  void observe(SimEvent event);

  // --- monitoring ---
  // The disks being picked or placed: touching them is the action's business, not a collision.
  std::set<int> handled;
  // Watches disk (held by `link` from now on) for leaving the cup or the vacuum being lost.
  void grasped(int disk, int link);
  void released(int disk);
  void releasedAll();
  bool holds(int disk) const;
  bool touches(int link, int disk) const;  // the link touches the disk now (distance <= 0)
  // Also log a held object touching the robot beyond the link holding it (a collision: the
  // robot pushes it out of the cup). Off by default: the holder's own contact aside, reports of
  // episodes that do not ask for it stay as they were.
  bool watch_held_against_robot = false;
  // Per monitored step, after the divergence checks of the joints: the executor's bookkeeping.
  std::function<void(const Eigen::VectorXd& q)> on_step;
  std::function<std::string(int disk)> object_name;   // "object 7"
  std::function<std::string(int link)> holder_name;   // "the suction cup", "cup 2"
  // A wall-clock limit from the episode's start (0: none): the next step after it runs out logs
  // a fatal time_limit failure and sets timed_out.
  void limitWallTime(double seconds, std::chrono::steady_clock::time_point start);
  bool overTime() const;
  bool timed_out = false;
  mutable SimTiming timing;  // solve() is const; its time counts all the same

  Eigen::VectorXd q_cmd;  // last commanded joint positions
  TrajectoryLimits limits;
  int action = -1;  // the action or operation being executed; -1 outside them
  bool fatal = false, diverged = false;

 private:
  void monitor();

  const EpisodeDef& def_;
  robots::Rig rig_;
  std::vector<Failure>& failures_;
  std::unique_ptr<World> world_;
  long observe_every_ = 0;
  struct Held {
    int disk, link;
    Eigen::Vector3d in_link;  // the disk's centre in the link frame when grasped
    bool lifted;              // has been lifted clear of the table since
  };
  bool lifted(int disk) const;
  static constexpr int kTableId = -2;           // the table (and walls) in touched_
  static constexpr int kRobotId = -3;  // kRobotId - link: a robot link touched by a held disk
  static constexpr double kLiftedHeight = 0.001;  // [m] above its resting height
  std::vector<Held> held_;
  std::set<std::pair<int, int>> touched_;  // (action, disk or kTableId) collisions already logged
  double time_limit_s_ = 0;
  std::chrono::steady_clock::time_point wall_start_;
};

}  // namespace rearrange::sim::detail
