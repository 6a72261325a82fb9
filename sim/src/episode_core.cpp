#include "episode_core.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rearrange/sim/motion.h"

namespace rearrange::sim::detail {
namespace {

// Runs f, adding its wall time to `total` (also when it throws: an abort ends an episode).
template <typename F>
auto timed(double& total, F&& f) {
  struct Add {
    double& total;
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    ~Add() { total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }
  } add{total};
  return f();
}

}  // namespace

using Eigen::Vector3d;
using Eigen::VectorXd;

std::string fmt(double v, int precision) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

EpisodeCore::EpisodeCore(const EpisodeDef& def, robots::Rig rig, std::vector<Failure>& failures)
    : def_(def), rig_(std::move(rig)), failures_(failures) {
  observe_every_ = static_cast<long>(std::lround(def.observer_period_s / def.world.time_step));
  object_name = [](int disk) { return "object " + std::to_string(disk); };
  holder_name = [](int) { return std::string("the suction cup"); };
}

void EpisodeCore::buildWorld(const WorldDef& world, const std::vector<DiskDef>& disks, const VectorXd& q0) {
  world_ = std::make_unique<World>(world, disks, rig_.model, rig_.base, q0);
  q_cmd = q0;
}

TrajectoryLimits EpisodeCore::jointLimits(double base_acceleration) const {
  const robots::RobotModel& m = rig_.model;
  TrajectoryLimits l;
  l.max_velocity = VectorXd(m.dof());
  l.max_acceleration = VectorXd::Constant(m.dof(), def_.joint_acceleration);
  for (int j = 0; j < m.dof(); ++j)
    l.max_velocity[j] = m.joints[static_cast<std::size_t>(j)].max_velocity *
                        (j < rig_.first_arm_joint ? 1.0 : def_.joint_speed_fraction);
  // the base drives gently: a carried disk hangs on the cup's constraint
  for (int j = 0; j < rig_.first_arm_joint; ++j) l.max_acceleration[j] = base_acceleration;
  l.max_tool_acceleration = 2.0;
  return l;
}

void EpisodeCore::fail(FailureKind kind, const std::string& message, bool is_fatal) {
  failures_.push_back({action, kind, message});
  if (is_fatal) {
    fatal = true;
    throw Abort{};
  }
}

bool EpisodeCore::solve(const IkChain& chain, const Vector3d& p, const VectorXd& seed, VectorXd& q, FailureKind& kind,
                        std::string& message) const {
  const robots::IkResult r = timed(timing.motion_s, [&] { return robots::solveToolDown(rig_, *chain.model, p, seed); });
  q = r.q;
  if (r.ok) return true;
  // far from every start: outside the workspace
  kind = r.position_error > 0.005 ? FailureKind::kUnreachable : FailureKind::kIkFailed;
  message = chain.name(p) + ": best IK error " + fmt(r.position_error / chain.unit * 1000, 3) + " mm after " +
            std::to_string(r.starts) + " starts";
  return false;
}

JointTrajectory EpisodeCore::straightLine(const IkChain& chain, const Vector3d& to, double speed, bool fatal_on_failure) {
  const int n_chain = chain.model->dof();
  VectorXd arm = q_cmd.head(n_chain);
  const Vector3d from = chain.model->toolPose(rig_.base, arm).translation();
  const int n = std::max(1, static_cast<int>(std::ceil((to - from).norm() / def_.waypoint_spacing)));
  std::vector<VectorXd> qs{q_cmd};
  std::vector<Vector3d> xs{from};
  for (int k = 1; k <= n; ++k) {
    const Vector3d p = from + (to - from) * (static_cast<double>(k) / n);
    FailureKind kind;
    std::string message;
    const VectorXd last = arm;
    if (!solve(chain, p, last, arm, kind, message)) {
      if (fatal_on_failure) fail(kind, message, true);
      return {};
    }
    Eigen::Index joint = 0;
    const double step = (arm - last).cwiseAbs().maxCoeff(&joint);
    if (step > kMaxWaypointJointStep) {
      if (fatal_on_failure)
        fail(FailureKind::kIkFailed,
             chain.name(p) + ": IK left the arm's branch on the straight path (joint " +
                 chain.model->joints[static_cast<std::size_t>(joint)].name + " would jump " +
                 fmt(step, 3) + " rad)",
             true);
      return {};
    }
    VectorXd q = q_cmd;
    q.head(n_chain) = arm;
    qs.push_back(q);
    xs.push_back(p);
  }
  TrajectoryLimits lim = limits;
  lim.max_tool_speed = speed;
  return timed(timing.motion_s, [&] { return JointTrajectory(qs, lim, xs); });
}

bool EpisodeCore::follow(const JointTrajectory& traj, const std::function<bool()>& stop) {
  return followTrajectory(*world_, traj, q_cmd, [this] { stepOnce(); }, stop);
}

void EpisodeCore::hold(double seconds) { holdPosture(*world_, q_cmd, seconds, [this] { stepOnce(); }); }

void EpisodeCore::freeze() {
  q_cmd = world_->jointPositions();
  world_->setJointTargets(q_cmd, VectorXd::Zero(q_cmd.size()));
}

void EpisodeCore::settle(const std::function<bool(std::size_t)>& at_rest) {
  settleDisks(*world_, q_cmd, def_.settle_max_s, [this] { stepOnce(); }, at_rest);
}

void EpisodeCore::limitWallTime(double seconds, std::chrono::steady_clock::time_point start) {
  time_limit_s_ = seconds;
  wall_start_ = start;
}

bool EpisodeCore::overTime() const {
  return time_limit_s_ > 0 &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count() > time_limit_s_;
}

void EpisodeCore::stepOnce() {
  // one clock read per step is nothing beside a Bullet step; settling steps too, so it ends at
  // once after the limit
  if (time_limit_s_ > 0) {
    if (timed_out) {
      diverged = true;  // skip settling
      throw Abort{};
    }
    if (overTime()) {
      timed_out = diverged = true;
      std::ostringstream ss;
      ss << "the wall-clock time limit of " << time_limit_s_ << " s ran out";
      fail(FailureKind::kTimeLimit, ss.str(), true);
    }
  }
  timed(timing.physics_s, [&] { world_->step(); });
  timed(timing.monitoring_s, [&] { monitor(); });
  if (def_.observer && observe_every_ > 0 && world_->steps() % observe_every_ == 0) observe(SimEvent::kStep);
}

void EpisodeCore::observe(SimEvent event) {
  if (def_.observer) timed(timing.observers_s, [&] { def_.observer(event, action, *world_); });
}

void EpisodeCore::grasped(int disk, int link) {
  const Vector3d centre = world_->diskPose(static_cast<std::size_t>(disk)).translation();
  const Eigen::Isometry3d pose = rig_.model.linkPoses(rig_.base, world_->jointPositions())[static_cast<std::size_t>(link)];
  held_.push_back({disk, link, pose.inverse() * centre, false});
}

void EpisodeCore::released(int disk) {
  held_.erase(std::remove_if(held_.begin(), held_.end(), [&](const Held& h) { return h.disk == disk; }), held_.end());
}

void EpisodeCore::releasedAll() { held_.clear(); }

bool EpisodeCore::lifted(int disk) const {
  return std::any_of(held_.begin(), held_.end(), [&](const Held& h) { return h.disk == disk && h.lifted; });
}

bool EpisodeCore::holds(int disk) const {
  return std::any_of(held_.begin(), held_.end(), [&](const Held& h) { return h.disk == disk; });
}

bool EpisodeCore::touches(int link, int disk) const {
  for (const Contact& c : world_->contacts(0.0)) {
    if (c.a_kind == Contact::kRobot && c.b_kind == Contact::kDisk && c.a == link && c.b == disk) return true;
    if (c.b_kind == Contact::kRobot && c.a_kind == Contact::kDisk && c.b == link && c.a == disk) return true;
  }
  return false;
}

void EpisodeCore::monitor() {
  const VectorXd q = world_->jointPositions();
  if (!q.allFinite()) {
    diverged = true;
    fail(FailureKind::kPhysicsDiverged, "joint positions are not finite at t = " + fmt(world_->time()) + " s", true);
  }
  if (on_step) on_step(q);
  for (std::size_t i = 0; i < world_->diskCount(); ++i) {
    const Vector3d p = world_->diskPose(i).translation();
    if (!p.allFinite() || world_->diskLinearVelocity(i).norm() > 20.0) {
      diverged = true;
      fail(FailureKind::kPhysicsDiverged,
           object_name(static_cast<int>(i)) + " state blew up at t = " + fmt(world_->time()) + " s", true);
    }
  }
  if (!held_.empty()) {
    const std::vector<Eigen::Isometry3d> links = world_->linkPoses();  // at q
    for (const Held& h : held_) {
      if (world_->heldBy(h.link) != h.disk)
        fail(FailureKind::kObjectDropped, object_name(h.disk) + ": " + holder_name(h.link) + " lost it", true);
      const Vector3d p = world_->diskPose(static_cast<std::size_t>(h.disk)).translation();
      if ((p - links[static_cast<std::size_t>(h.link)] * h.in_link).norm() > 0.005)
        fail(FailureKind::kObjectDropped, object_name(h.disk) + " left " + holder_name(h.link), true);
    }
  }
  // the robot, or an object it holds, touching an object it does not handle or the table
  for (Held& h : held_)
    if (!h.lifted && world_->diskPose(static_cast<std::size_t>(h.disk)).translation().z() >
                         world_->definition().disk_height / 2 + kLiftedHeight)
      h.lifted = true;
  for (const Contact& c : world_->contacts(-def_.contact_depth)) {
    if (watch_held_against_robot && c.a_kind != c.b_kind &&
        (c.a_kind == Contact::kRobot || c.b_kind == Contact::kRobot) &&
        (c.a_kind == Contact::kDisk || c.b_kind == Contact::kDisk)) {
      const int disk = c.a_kind == Contact::kDisk ? c.a : c.b,
                link = c.a_kind == Contact::kRobot ? c.a : c.b;
      if (holds(disk)) {
        const bool holder = std::any_of(held_.begin(), held_.end(), [&](const Held& h) {
          return h.disk == disk && h.link == link;
        });
        if (!holder && touched_.insert({action, kRobotId - link}).second)
          fail(FailureKind::kCollision,
               "held " + object_name(disk) + " touched the robot (" +
                   rig_.model.links[static_cast<std::size_t>(link)].name + ")",
               false);
        continue;
      }
    }
    bool found = false;
    int other = 0;  // a disk, or kTableId
    std::string who;
    for (int side = 0; side < 2 && !found; ++side) {
      const Contact::Kind me = side ? c.b_kind : c.a_kind, them = side ? c.a_kind : c.b_kind;
      const int mine = side ? c.b : c.a, theirs = side ? c.a : c.b;
      if (them == Contact::kDisk ? holds(theirs) : them != Contact::kTable) continue;
      if (me == Contact::kRobot) {
        who = "the robot (" + rig_.model.links[static_cast<std::size_t>(mine)].name + ")";
      } else if (me == Contact::kDisk && holds(mine)) {
        // a held object rests on the table until it is lifted off it
        if (them == Contact::kTable && !lifted(mine)) continue;
        who = "held " + object_name(mine);
      } else {
        continue;
      }
      found = true;
      other = them == Contact::kTable ? kTableId : theirs;
    }
    if (!found || handled.count(other)) continue;
    if (!touched_.insert({action, other}).second) continue;
    fail(FailureKind::kCollision, who + " touched " + (other == kTableId ? std::string("the table") : object_name(other)),
         false);
  }
}

}  // namespace rearrange::sim::detail
