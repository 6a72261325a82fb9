#include "rearrange/sim/executor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <set>
#include <sstream>
#include <utility>

#include "episode_core.h"
#include "rearrange/common/input_error.h"
#include "rearrange/robots/rig.h"
#include "rearrange/sim/base_path.h"
#include "rearrange/tabletop/cost.h"
#include "replan.h"

namespace rearrange::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::VectorXd;
namespace tt = rearrange::tabletop;

using detail::Abort;
using detail::fmt;

std::string point(const tt::Vec2& p) { return "(" + fmt(p.x()) + ", " + fmt(p.y()) + ")"; }

bool isMobile(const tt::Instance& inst) { return inst.robot().type == tt::RobotType::kMobile; }

robots::Rig rigFor(const tt::Instance& inst, const SimConfig& cfg) {
  if (isMobile(inst)) return robots::mobileKr5Rig(cfg.mobile, cfg.cup);
  return robots::stationaryKr5Rig(inst.table().width * cfg.world_scale, cfg.mount, cfg.cup);
}

class Episode {
 public:
  Episode(const tt::Instance& inst, const tt::Plan& plan, const SimConfig& cfg)
      : inst_(inst), plan_(plan), cfg_(cfg), s_(cfg.world_scale), core_(cfg, rigFor(inst, cfg), report_.failures) {
    mobile_ = isMobile(inst);
    core_.object_name = [this](int disk) { return "object " + std::to_string(inst_.disk(static_cast<std::size_t>(disk)).id); };
    core_.on_step = [this](const VectorXd& q) { track(q); };
    chain_.model = &model_;
    chain_.unit = s_;
    chain_.name = [this](const Vector3d& p) {
      return "tool point (" + fmt(p.x() / s_) + ", " + fmt(p.y() / s_) + ") at height " + fmt(p.z() / s_);
    };
    report_.robot = tt::robotTypeName(inst.robot().type);
    report_.tolerance_mm = cfg.tolerance_mm;
    report_.world_scale = s_;
    report_.time_step_s = cfg.world.time_step;
    report_.robot_dynamics = cfg.world.robot_dynamics;
    report_.model_travel = tt::planCost(inst, plan.actions).travel;
    report_.stands = mobile_ && (inst.robot().reach || std::any_of(plan.actions.begin(), plan.actions.end(), [](const tt::Action& a) {
                                   return a.pick_stand || a.place_stand;
                                 }));
    if (report_.stands) {
      // the plan's way round the table, as planCost takes it, turns round corners too
      tt::Vec2 at = inst.robot().start;
      for (const tt::Action& a : plan.actions)
        for (const tt::Vec2& to : {a.pick_stand ? *a.pick_stand : a.pick, a.place_stand ? *a.place_stand : a.place}) {
          report_.model_corners += cornersPassed(inst.table(), at, to);
          at = to;
        }
      report_.model_base_path =
          report_.model_travel + report_.model_corners * cfg.mobile.clearance * M_PI / 2 / s_;
    }
    reach_ = mobile_ && inst.robot().reach.has_value();
    core_.watch_held_against_robot = reach_;
    table_ = tt::Table{inst.table().width * s_, inst.table().height * s_};
    h_ = cfg.disk_height * s_;
    safe_z_ = (2 * cfg.disk_height + cfg.clearance) * s_;
    clearance_ = cfg.mobile.clearance;
    if (closed_) {
      report_.observed_by = closed_->observe;
      correct_m_ = (closed_->correct_mm < 0 ? cfg.tolerance_mm / 2 : closed_->correct_mm) / 1000;
    }
    if (perturb_) {
      report_.perturbation = PerturbationRecord{};
      report_.perturbation->definition = *perturb_;
      report_.perturbation->seed = cfg.perturbation_seed;
    }
  }

  SimReport run() {
    const auto wall_start = std::chrono::steady_clock::now();
    build();
    observe(SimEvent::kStart);
    script_ = plan_.actions;
    if (!fatal_) pushObjects();  // faults at action -1: the start poses are off
    if (closed_ && !fatal_) look();
    // Actions are numbered in the order executed (the plan's indices when open loop); in closed
    // loop a re-plan replaces script_ from a position on.
    for (std::size_t i = 0; i < script_.size() && !fatal_;) {
      action_ = static_cast<int>(report_.actions.size());
      pushObjects();
      if (closed_ && blocked(script_[i]) && replan("blocked", i) && i >= script_.size()) break;
      tt::Action a = script_[i];
      const int index = inst_.indexOf(a.object);
      if (closed_ && index >= 0) a.pick = believed_[static_cast<std::size_t>(index)];
      ActionResult ar;
      ar.index = action_;
      ar.object = a.object;
      const double t0 = world_->time(), ee0 = ee_path_, base0 = base_path_;
      const std::size_t failures_before = report_.failures.size();
      try {
        execute(a);
        ar.completed = true;
      } catch (const Abort&) {
      }
      ar.sim_time_s = world_->time() - t0;
      ar.ee_path = (ee_path_ - ee0) / s_;
      ar.base_path = (base_path_ - base0) / s_;
      report_.actions.push_back(ar);
      // a failed action's position gets the re-planned tail, which retries it
      const bool retry = closed_ && recoverAfterAction(ar.completed, a, index, failures_before, i);
      if (!retry) ++i;
    }
    if (closed_ && !fatal_) {
      action_ = -1;
      park();
      look();
      correctObjects(true);
    }
    action_ = -1;
    try {
      if (!diverged_) {
        if (world_->held() >= 0) world_->release();
        core_.releasedAll();
        handle(-1);
        settle();
      }
    } catch (const Abort&) {
    }
    finish();
    observe(SimEvent::kEnd);
    report_.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    report_.timing = core_.timing;
    return report_;
  }

 private:
  const tt::Instance& inst_;
  const tt::Plan& plan_;
  const SimConfig& cfg_;
  const double s_;
  SimReport report_;
  detail::EpisodeCore core_;
  // the core's world, posture and state under the names the script uses
  const robots::RobotModel& model_ = core_.model();
  const Isometry3d& base_ = core_.rig().base;
  World* world_ = nullptr;
  VectorXd& q_cmd_ = core_.q_cmd;
  int& action_ = core_.action;
  bool& fatal_ = core_.fatal;
  bool& diverged_ = core_.diverged;
  detail::IkChain chain_;
  bool mobile_ = false;
  // a mobile instance with reach (executed at real scale, world_scale = stand_reach / reach):
  // the base stays where it is between a pick and a place from the same stand, a held disk is
  // carried clear of the base, and a held disk touching the robot is a collision. Episodes of
  // other instances run as before, byte for byte.
  bool reach_ = false;
  tt::Table table_;
  double h_ = 0, safe_z_ = 0, clearance_ = 0;
  TrajectoryLimits base_limits_;

  std::vector<tt::Action> script_;  // the plan's actions; closed loop: re-planned tails
  int handled_ = -1;  // disk index being handled (descent to retreat)
  void handle(int disk) {
    handled_ = disk;
    core_.handled.clear();
    if (disk >= 0) core_.handled.insert(disk);
  }
  // perturbations (perturbation.h): null without one, and then nothing below is used
  const Perturbation* perturb_ = cfg_.perturbation ? &*cfg_.perturbation : nullptr;
  Rng grasp_rng_ = perturbationRng(cfg_.perturbation_seed, PerturbationStream::kGraspOffset);
  Rng base_rng_ = perturbationRng(cfg_.perturbation_seed, PerturbationStream::kBasePose);
  Rng observation_rng_ = perturbationRng(cfg_.perturbation_seed, PerturbationStream::kObservation);
  Vector3d base_error_ = Vector3d::Zero();  // [m] mobile: real base position - believed
  std::vector<Vector3d> reference_;  // disturbance reference positions (world)
  std::vector<bool> disturbed_;
  // where the robot believes the held disk's centre is in the tool frame: where it is, less
  // what a perturbation hides from it (start pose, grasp miss, base error at the pick)
  Vector3d believed_in_tool_ = Vector3d::Zero();
  Vector3d grasp_in_tool_ = Vector3d::Zero();  // where it really is
  // open loop, perturbed: per disk, where it really is less where the robot believes it is
  // (world frame, horizontal), and the base's localisation error when that was so; a start
  // pose error at first, the in-hand error of its last place after that
  std::vector<Vector3d> hidden_, hidden_base_error_;
  double ee_path_ = 0, base_path_ = 0;
  Vector2d last_tcp_ = Vector2d::Zero(), last_base_ = Vector2d::Zero();
  // closed loop (closed_loop.h): null when open loop, and then nothing below is used
  const ClosedLoopDef* closed_ = cfg_.closed_loop ? &*cfg_.closed_loop : nullptr;
  double correct_m_ = 0;              // instance units
  std::vector<tt::Vec2> believed_;    // where the robot last saw each object (instance units)
  std::vector<bool> at_goal_;         // placed at its goal by the robot (corrections watch it)
  std::vector<bool> seen_;            // seen in the last look (an unseen object is where it was put)
  std::vector<int> corrections_, place_adjustments_;

  Vector3d toWorld(const tt::Vec2& p, double z) const { return Vector3d(p.x() * s_, p.y() * s_, z); }

  // A tool target the robot computes in its belief (the instance's frame, its base where it
  // thinks it stopped), where the tool really goes: shifted by the base's localisation error.
  Vector3d aim(const Vector3d& believed) const { return perturb_ ? Vector3d(believed + base_error_) : believed; }

  void fail(FailureKind kind, const std::string& message, bool fatal) { core_.fail(kind, message, fatal); }

  // --- set-up ---------------------------------------------------------------------------

  void build() {
    WorldDef wd = cfg_.world;
    wd.table_width = table_.width;
    wd.table_depth = table_.height;
    wd.disk_height = h_;
    std::vector<DiskDef> disks;
    for (const tt::Disk& d : inst_.disks()) disks.push_back({d.radius * s_, d.start * s_});
    if (perturb_) perturbObjects(disks);

    VectorXd q0 = core_.rig().home;
    if (mobile_) {
      const BasePose stop = baseStop(table_, inst_.robot().start * s_, clearance_);
      q0.head(3) << stop.x, stop.y, stop.yaw;
      q0 = solveOrThrow(carryPoint(q0), q0, "start posture");
    } else {
      q0 = solveOrThrow(toWorld(inst_.robot().start, safe_z_), q0, "start posture");
    }
    core_.limits = core_.jointLimits(cfg_.base_acceleration);
    base_limits_ = core_.limits;
    base_limits_.max_tool_speed = 0;
    base_limits_.max_tool_acceleration = 0;

    core_.buildWorld(wd, disks, q0);
    world_ = &core_.world();
    reference_.resize(disks.size());
    disturbed_.assign(disks.size(), false);
    for (std::size_t i = 0; i < disks.size(); ++i) reference_[i] = world_->diskPose(i).translation();
    believed_ = inst_.startArrangement();
    at_goal_.assign(disks.size(), false);
    seen_.assign(disks.size(), false);
    corrections_.assign(disks.size(), 0);
    place_adjustments_.assign(disks.size(), 0);
    last_tcp_ = world_->toolPose().translation().head<2>();
    last_base_ = mobile_ ? Vector2d(q0[0], q0[1]) : Vector2d(base_.translation().head<2>());
  }

  // Real starts, friction and mass of every disk, drawn and recorded.
  void perturbObjects(std::vector<DiskDef>& disks) {
    const std::uint64_t seed = cfg_.perturbation_seed;
    Rng start_rng = perturbationRng(seed, PerturbationStream::kStartPose);
    Rng friction_rng = perturbationRng(seed, PerturbationStream::kFriction);
    Rng mass_rng = perturbationRng(seed, PerturbationStream::kMassScale);
    const std::vector<StartDraw> starts = drawStartOffsets(inst_, perturb_->start_pose_mm, start_rng);
    hidden_.assign(disks.size(), Vector3d::Zero());
    hidden_base_error_.assign(disks.size(), Vector3d::Zero());
    for (std::size_t i = 0; i < disks.size(); ++i) {
      PerturbationRecord::Object o;
      o.id = inst_.disk(i).id;
      o.start_offset_mm = starts[i].offset * 1000;
      o.start_attempts = starts[i].attempts;
      o.start_kept_nominal = starts[i].kept_nominal;
      disks[i].xy = (inst_.disk(i).start + starts[i].offset) * s_;
      hidden_[i] << starts[i].offset * s_, 0;
      if (perturb_->friction) {
        o.friction = uniformReal(friction_rng, perturb_->friction->lo, perturb_->friction->hi);
        disks[i].friction = *o.friction;
      }
      if (perturb_->mass_scale) {
        o.mass_scale = uniformReal(mass_rng, perturb_->mass_scale->lo, perturb_->mass_scale->hi);
        disks[i].mass_scale = *o.mass_scale;
      }
      report_.perturbation->objects.push_back(o);
    }
  }

  // IK for the start posture; the start must be reachable or the instance is not executable.
  VectorXd solveOrThrow(const Vector3d& p, const VectorXd& seed, const char* what) {
    VectorXd q;
    FailureKind kind;
    std::string message;
    if (!solve(p, seed, q, kind, message)) {
      report_.failures.push_back({-1, kind, std::string(what) + ": " + message});
      fatal_ = true;
      return seed;
    }
    return q;
  }

  // --- kinematics -------------------------------------------------------------------------

  bool solve(const Vector3d& p, const VectorXd& seed, VectorXd& q, FailureKind& kind, std::string& message) const {
    return core_.solve(chain_, p, seed, q, kind, message);
  }

  // Joint waypoints of a straight tool path from the commanded posture to `to`.
  JointTrajectory cartesian(const Vector3d& to, double speed, bool fatal_on_failure = true) {
    return core_.straightLine(chain_, to, speed, fatal_on_failure);
  }

  // Tool point the mobile arm carries things at while the base drives: ahead of the base, over
  // the table's edge, at the safe height. With reach, a held disk's near edge stays
  // kCarryGap in front of the base's front face: at real scale (world_scale = stand_reach /
  // reach, up to 0.6 at reach 0.5) a large disk carried 4 cm over the edge reached into the base
  // box, which pushed it out of the cup (#16: object_dropped while driving).
  static constexpr double kCarryGap = 0.01;  // [m]
  Vector3d carryPoint(const VectorXd& q) const {
    const double yaw = q[2];
    double ahead = clearance_ + 0.04;
    const int held = world_ ? world_->held() : -1;
    if (reach_ && held >= 0)
      ahead = std::max(ahead, cfg_.mobile.half_width +
                                  inst_.radius(static_cast<std::size_t>(held)) * s_ +
                                  heldOffset(q).norm() + kCarryGap);
    return Vector3d(q[0] + ahead * std::cos(yaw), q[1] + ahead * std::sin(yaw), safe_z_);
  }

  // --- stepping ---------------------------------------------------------------------------

  bool follow(const JointTrajectory& traj, const std::function<bool()>& stop = {}) { return core_.follow(traj, stop); }
  void hold(double seconds) { core_.hold(seconds); }
  void observe(SimEvent event) { core_.observe(event); }

  // Per step: the executed planar paths, and objects not handled that moved (disturbed).
  // q: the world's measured joint positions (EpisodeCore::on_step)
  void track(const VectorXd& q) {
    const Vector2d tcp = world_->toolPose().translation().head<2>();
    ee_path_ += (tcp - last_tcp_).norm();
    last_tcp_ = tcp;
    if (mobile_) {
      const Vector2d b(q[0], q[1]);
      base_path_ += (b - last_base_).norm();
      last_base_ = b;
    }
    const double disturb = cfg_.disturb_mm / 1000 * s_;
    for (std::size_t i = 0; i < world_->diskCount(); ++i) {
      if (static_cast<int>(i) == handled_ || disturbed_[i]) continue;
      if ((world_->diskPose(i).translation() - reference_[i]).head<2>().norm() > disturb) disturbed_[i] = true;
    }
  }

  // Horizontal offset from the tool point to the held disk's centre at posture q.
  Vector3d heldOffset(const VectorXd& q) const {
    Vector3d o = model_.toolPose(base_, q).linear() * believed_in_tool_;
    o.z() = 0;
    return o;
  }

  bool toolTouches(int disk) const { return core_.touches(core_.rig().tool_link, disk); }

  // --- the action sequence ----------------------------------------------------------------

  // Where the base stands for a location: at the action's stand (a boundary point) when it
  // gives one, else at the boundary point closest to the location.
  BasePose stopFor(const tt::Vec2& location, const std::optional<tt::Vec2>& stand) const {
    return baseStop(table_, (stand ? *stand : location) * s_, clearance_);
  }

  static constexpr double kSameStop = 1e-4;  // [m], [rad]: the base is at its stop
  void driveTo(const tt::Vec2& location, const std::optional<tt::Vec2>& stand) {
    if (!mobile_) return;
    const BasePose stop = stopFor(location, stand);
    // where the base believes it is (perturbed: the real base is base_error_ off)
    const Vector2d here = Vector2d(q_cmd_[0], q_cmd_[1]) - (perturb_ ? Vector2d(base_error_.head<2>()) : Vector2d::Zero());
    // the grasp holds the measured posture, the base's joints a few micrometres off their stop:
    // with reach, a place from the pick's stand does not drive (nor fold the arm to carry)
    const double same = reach_ ? kSameStop : 1e-9;
    if ((Vector2d(stop.x, stop.y) - here).norm() < same &&
        std::abs(std::remainder(stop.yaw - q_cmd_[2], 2 * M_PI)) < same)
      return;
    // arm to its carry posture, then the base along the perimeter path with the arm still
    follow(cartesian(carryPoint(q_cmd_), cfg_.tool_speed));
    const std::vector<BasePose> path =
        basePath(table_, here, Vector2d(stop.x, stop.y), clearance_, 0.01, q_cmd_[2]);
    // perturbed: the real base drifts from the old localisation error to a new one on the way
    const Vector2d error_from = base_error_.head<2>();
    Vector2d error_to = error_from;
    if (perturb_ && perturb_->base_pose_mm > 0) {
      error_to = normal2(base_rng_, perturb_->base_pose_mm) / 1000 * s_;
      report_.perturbation->base_stops.push_back({action_, error_to / s_ * 1000});
    }
    std::vector<VectorXd> qs;
    for (std::size_t k = 0; k < path.size(); ++k) {
      const BasePose& p = path[k];
      VectorXd q = q_cmd_;
      q.head(3) << p.x, p.y, p.yaw;
      if (perturb_) {
        const double f = path.size() > 1 ? static_cast<double>(k) / static_cast<double>(path.size() - 1) : 1.0;
        q.head(2) += error_from + (error_to - error_from) * f;
      }
      qs.push_back(q);
    }
    follow(JointTrajectory(qs, base_limits_));
    base_error_.head<2>() = error_to;
    // the path turns a quarter round each corner it passes, on a quarter circle of radius clearance
    const long corners = std::lround(std::abs(path.back().yaw - path.front().yaw) / (M_PI / 2));
    report_.base_corners += static_cast<int>(corners);
    report_.base_corner_path += static_cast<double>(corners) * clearance_ * M_PI / 2 / s_;
  }

  void execute(const tt::Action& a) {
    const int index = inst_.indexOf(a.object);
    if (index < 0) fail(FailureKind::kInvalidAction, "unknown object id " + std::to_string(a.object), true);
    const std::string obj = "object " + std::to_string(a.object);
    for (const tt::Vec2* p : {&a.pick, &a.place})
      if (!std::isfinite(p->x()) || !std::isfinite(p->y()))
        fail(FailureKind::kInvalidAction, obj + ": pick or place is not a finite point", true);

    // the pick and place poses first, from where the base will stand (the action's stand or the
    // closest boundary point): out of reach is
    // "unreachable" and nothing moves; a failure on the way there is "ik_failed"
    for (const tt::Vec2* p : {&a.pick, &a.place}) {
      VectorXd seed = q_cmd_;
      if (mobile_) {
        const BasePose stop = stopFor(*p, p == &a.pick ? a.pick_stand : a.place_stand);
        seed.head(3) << stop.x, stop.y, stop.yaw;
      }
      for (double z : {safe_z_, h_}) {
        VectorXd q;
        FailureKind kind;
        std::string message;
        if (!solve(toWorld(*p, z), seed, q, kind, message))
          fail(FailureKind::kUnreachable, obj + (p == &a.pick ? " pick " : " place ") + point(*p) + ": " + message, true);
      }
    }

    // pick (perturbed: the cup misses where it aims by a drawn offset)
    driveTo(a.pick, a.pick_stand);
    Vector3d miss = Vector3d::Zero();
    if (perturb_ && perturb_->grasp_offset_mm > 0) {
      const Vector2d m = normal2(grasp_rng_, perturb_->grasp_offset_mm) / 1000;
      report_.perturbation->grasps.push_back({action_, m * 1000});
      miss << m * s_, 0;
    }
    const auto pickAt = [&](double z) { return perturb_ ? Vector3d(aim(toWorld(a.pick, z)) + miss) : toWorld(a.pick, z); };
    follow(cartesian(pickAt(safe_z_), cfg_.tool_speed));
    handle(index);
    // descend until the cup touches the disk top; 3 mm further is the end of the search
    const bool touched = follow(cartesian(pickAt(h_ - 0.003), cfg_.slow_tool_speed),
                                [&] { return toolTouches(index); });
    if (!touched) fail(FailureKind::kGraspFailed, obj + ": no contact with it below the cup at " + point(a.pick), true);
    // hold the posture measured at contact: the commanded one leads it by the motors' tracking
    // lag (a few tenths of a millimetre at descent speed), and holding that would go on pressing
    // the cup into the disk and the disk into the table while it is attached
    q_cmd_ = world_->jointPositions();
    world_->setJointTargets(q_cmd_, VectorXd::Zero(q_cmd_.size()));
    world_->attach(static_cast<std::size_t>(index));
    core_.grasped(index, core_.rig().tool_link);
    const Isometry3d tool_at_grasp = model_.toolPose(base_, q_cmd_);
    const Vector3d centre = world_->diskPose(static_cast<std::size_t>(index)).translation();
    grasp_in_tool_ = tool_at_grasp.inverse() * centre;
    believed_in_tool_ = grasp_in_tool_;
    // the robot takes the disk to be where it last put it or the instance says, and its cup
    // where it aimed (closed loop: where it saw the disk, which is where it aimed the cup)
    const std::size_t i = static_cast<std::size_t>(index);
    if (perturb_ && closed_) {
      Vector3d aimed = pickAt(0);
      aimed.z() = centre.z();
      believed_in_tool_ = tool_at_grasp.inverse() * aimed;
    } else if (perturb_) {
      const Vector3d drift = base_error_ - hidden_base_error_[i];
      believed_in_tool_ = tool_at_grasp.inverse() * (centre - (hidden_[i] - drift - miss));
    }
    hold(cfg_.dwell_s);
    follow(cartesian(pickAt(safe_z_), cfg_.slow_tool_speed));
    dropIfProvoked();

    // place: the tool goes where the disk centre must be, less the in-hand offset. The offset
    // turns with the tool about its axis, which IK leaves free (a different shoulder yaw at the
    // place turns it by as much), so it is taken at the place posture, found by two rounds
    driveTo(a.place, a.place_stand);
    Vector3d offset = heldOffset(q_cmd_);
    for (int round = 0; round < 2; ++round) {
      VectorXd q;
      FailureKind kind;
      std::string message;
      if (solve(aim(toWorld(a.place, safe_z_)) - offset, q_cmd_, q, kind, message)) offset = heldOffset(q);
    }
    follow(cartesian(aim(toWorld(a.place, safe_z_)) - offset, cfg_.tool_speed));
    // the disk's bottom 0.5 mm above the table when released; the offset as it came out
    offset = heldOffset(q_cmd_);
    Vector3d release = aim(toWorld(a.place, h_ + 0.0005)) - offset;
    if (closed_) {
      // closed loop: the held object is seen above its place first, so it goes down straight
      // where it is to be, not beside it by the grasp's miss into a neighbour
      hold(cfg_.dwell_s / 2);
      adjustBeforeRelease(index, a.place);
      const Vector3d above = model_.toolPose(base_, q_cmd_).translation();
      release = Vector3d(above.x(), above.y(), release.z());
    }
    follow(cartesian(release, cfg_.slow_tool_speed));
    // the joint motors hold the arm a little off its command (up to 0.3 mm at the stationary
    // arm's tool, measured): shift the command by the measured tool error, as an outer loop on
    // the joint encoders would
    for (int round = 0; round < 2; ++round) {
      hold(cfg_.dwell_s / 2);
      Vector3d error = release - world_->toolPose().translation();
      error.z() = 0;
      if (error.norm() < 1e-5) break;
      follow(cartesian(model_.toolPose(base_, q_cmd_).translation() + error, cfg_.slow_tool_speed));
    }
    if (closed_) adjustBeforeRelease(index, a.place);
    hold(cfg_.dwell_s);
    if (perturb_ && !closed_) {
      // what the robot's belief of the held disk misses goes down with it
      hidden_[static_cast<std::size_t>(index)] = model_.toolPose(base_, world_->jointPositions()).linear() *
                                                 (grasp_in_tool_ - believed_in_tool_);
      hidden_[static_cast<std::size_t>(index)].z() = 0;
      hidden_base_error_[static_cast<std::size_t>(index)] = base_error_;
    }
    world_->release();
    core_.released(index);
    hold(cfg_.dwell_s);
    observe(SimEvent::kPlaced);
    // closed loop: straight up from where the adjustments left the tool
    Vector3d up = aim(toWorld(a.place, safe_z_)) - offset;
    if (closed_) {
      up = model_.toolPose(base_, q_cmd_).translation();
      up.z() = safe_z_;
    }
    follow(cartesian(up, cfg_.slow_tool_speed));
    reference_[static_cast<std::size_t>(index)] = world_->diskPose(static_cast<std::size_t>(index)).translation();
    handle(-1);
  }

  // --- provoked faults (SimConfig::faults) ------------------------------------------------

  // Holds the arm while a push settles; the monitor may end the episode (Abort: logged).
  void pushObjects() {
    try {
      pushObjectsNow();
    } catch (const Abort&) {
    }
  }

  void pushObjectsNow() {
    for (const Fault& f : cfg_.faults) {
      if (f.kind != Fault::kPush || f.action != action_) continue;
      const int index = inst_.indexOf(f.object);
      if (index < 0 || index == world_->held()) continue;
      const std::size_t i = static_cast<std::size_t>(index);
      world_->moveDisk(i, world_->diskPose(i).translation().head<2>() + f.offset_mm / 1000 * s_);
      hold(cfg_.dwell_s);
      // the push is the fault's doing, not the robot's: it does not count as a disturbance; and
      // it is hidden from what the robot believes, as a start-pose error is
      reference_[i] = world_->diskPose(i).translation();
      if (perturb_) hidden_[i].head<2>() += f.offset_mm / 1000 * s_;
    }
  }

  void dropIfProvoked() {
    for (const Fault& f : cfg_.faults)
      if (f.kind == Fault::kDrop && f.action == action_ && world_->held() >= 0) {
        world_->release();
        hold(cfg_.dwell_s);  // the vacuum sensor notices on the next step
      }
  }

  // --- closed loop (closed_loop.h) ---------------------------------------------------------

  // What the robot sees now, with the perturbation's observation noise.
  std::vector<std::optional<Vector2d>> observeTable() {
    std::vector<std::optional<Vector2d>> seen;
    if (cfg_.table_observer) {
      seen = cfg_.table_observer(*world_);
    } else {
      for (std::size_t i = 0; i < world_->diskCount(); ++i)
        seen.emplace_back(Vector2d(world_->diskPose(i).translation().head<2>() / s_));
    }
    seen.resize(world_->diskCount());
    if (perturb_ && perturb_->observation_mm > 0)
      for (auto& o : seen)
        if (o) *o += normal2(observation_rng_, perturb_->observation_mm) / 1000;
    return seen;
  }

  void look() {
    const auto seen = observeTable();
    for (std::size_t i = 0; i < seen.size(); ++i) {
      seen_[i] = seen[i].has_value();
      if (seen[i]) believed_[i] = *seen[i];
    }
  }

  // The arm out of the camera's way before the final look: the stationary arm's tool over its
  // start point, the mobile arm at its carry posture.
  void park() {
    try {
      follow(cartesian(mobile_ ? carryPoint(q_cmd_) : toWorld(inst_.robot().start, safe_z_), cfg_.tool_speed));
    } catch (const Abort&) {
    }
  }

  // Visual servoing at the place: the held object is seen at release height, and the tool is
  // shifted by its error until it is within half the correction threshold.
  void adjustBeforeRelease(int index, const tt::Vec2& target) {
    const std::size_t i = static_cast<std::size_t>(index);
    for (int round = 0; round < closed_->place_adjustments; ++round) {
      const auto seen = observeTable();
      if (!seen[i]) return;
      const Vector2d error = *seen[i] - target;
      if (error.norm() <= correct_m_ / 2) return;
      const Vector3d shift(-error.x() * s_, -error.y() * s_, 0);
      follow(cartesian(model_.toolPose(base_, q_cmd_).translation() + shift, cfg_.slow_tool_speed));
      hold(cfg_.dwell_s / 2);
      ++place_adjustments_[i];
    }
  }

  // An object the robot sees where the action would put its object.
  bool blocked(const tt::Action& a) const {
    const int index = inst_.indexOf(a.object);
    if (index < 0) return false;
    const double r = inst_.radius(static_cast<std::size_t>(index));
    for (std::size_t j = 0; j < believed_.size(); ++j)
      if (static_cast<int>(j) != index && (believed_[j] - a.place).norm() < r + inst_.radius(j) - correct_m_)
        return true;
    return false;
  }

  // Re-plans the rest of the script from what the robot sees (objects within the correction
  // threshold of their goals count as there). False when no re-plan is left or none was found.
  bool replan(const std::string& reason, std::size_t from) {
    if (static_cast<int>(report_.replans.size()) >= closed_->max_replans) return false;
    std::vector<tt::Vec2> seen = believed_;
    for (std::size_t j = 0; j < seen.size(); ++j)
      if ((seen[j] - inst_.disk(j).goal).norm() <= correct_m_) seen[j] = inst_.disk(j).goal;
    // the cost model starts where the robot is: its tool (stationary) or base (mobile) point
    const VectorXd q = world_->jointPositions();
    const Vector2d at = (mobile_ ? Vector2d(q[0], q[1]) : Vector2d(model_.toolPose(base_, q).translation().head<2>())) / s_;
    ReplanOutcome out = replanFromObserved(inst_, seen, at, *closed_);
    ReplanRecord rec;
    rec.action = action_;
    rec.reason = reason;
    rec.planner = closed_->replan_planner;
    rec.status = out.status;
    rec.planning_time_s = out.planning_time_s;
    if (out.plan) rec.actions = static_cast<int>(out.plan->actions.size());
    report_.replans.push_back(rec);
    if (!out.plan) return false;
    script_.resize(from);
    script_.insert(script_.end(), out.plan->actions.begin(), out.plan->actions.end());
    return true;
  }

  // After an action failed in a way the robot can see (a missed grasp, a dropped object), it
  // lets go, lifts the tool, lets the table come to rest and looks.
  bool recoverFromFailure() {
    const FailureKind kind = report_.failures.back().kind;
    if (diverged_ || (kind != FailureKind::kGraspFailed && kind != FailureKind::kObjectDropped)) return false;
    fatal_ = false;
    try {
      if (world_->held() >= 0) world_->release();
      core_.releasedAll();
      handle(-1);
      Vector3d up = model_.toolPose(base_, q_cmd_).translation();
      up.z() = safe_z_;
      follow(cartesian(up, cfg_.slow_tool_speed));
      hold(0.5);
    } catch (const Abort&) {
      return false;
    }
    for (std::size_t j = 0; j < world_->diskCount(); ++j) reference_[j] = world_->diskPose(j).translation();
    look();
    return true;
  }

  // True when the script was re-planned from position i (the failed action's), to run next.
  bool recoverAfterAction(bool completed, const tt::Action& a, int index, std::size_t failures_before,
                          std::size_t i) {
    if (!completed) {
      if (!recoverFromFailure()) return false;
      const std::string reason = failureKindName(report_.failures.back().kind);
      if (replan(reason, i)) {
        for (std::size_t f = failures_before; f < report_.failures.size(); ++f) report_.failures[f].recovered = true;
        return true;
      }
      fatal_ = true;
      report_.failures.push_back({action_, FailureKind::kReplanFailed, "no re-plan after " + reason, false});
      return false;
    }
    if (index >= 0) {
      believed_[static_cast<std::size_t>(index)] = a.place;
      if ((a.place - inst_.disk(static_cast<std::size_t>(index)).goal).norm() < 1e-9)
        at_goal_[static_cast<std::size_t>(index)] = true;
    }
    const std::vector<tt::Vec2> before = believed_;
    look();
    bool collided = false, moved = false;
    for (std::size_t f = failures_before; f < report_.failures.size(); ++f)
      collided = collided || report_.failures[f].kind == FailureKind::kCollision;
    for (std::size_t j = 0; j < before.size(); ++j)
      moved = moved || (static_cast<int>(j) != index && seen_[j] && (believed_[j] - before[j]).norm() > correct_m_);
    // a touch that moved nothing the robot can see needs no new plan
    if (collided && (!moved || replan("collision", i + 1)))
      for (std::size_t f = failures_before; f < report_.failures.size(); ++f) report_.failures[f].recovered = true;
    correctObjects(false);
    return false;
  }

  // Re-grasps and re-places every object seen more than the threshold from its goal: those the
  // robot put at their goals, or (at the end) every object.
  void correctObjects(bool every_object) {
    for (;;) {
      int worst = -1;
      for (std::size_t j = 0; j < believed_.size() && worst < 0; ++j)
        if ((every_object || at_goal_[j]) && seen_[j] && corrections_[j] < closed_->max_corrections &&
            (believed_[j] - inst_.disk(j).goal).norm() > correct_m_)
          worst = static_cast<int>(j);
      if (worst < 0 || fatal_) return;
      const std::size_t j = static_cast<std::size_t>(worst);
      CorrectionRecord rec;
      rec.action = action_;
      rec.object = inst_.disk(j).id;
      rec.observed_error_mm = (believed_[j] - inst_.disk(j).goal).norm() * 1000;
      rec.target[0] = inst_.disk(j).goal.x();
      rec.target[1] = inst_.disk(j).goal.y();
      ++corrections_[j];
      const std::size_t failures_before = report_.failures.size();
      try {
        execute(tt::Action{inst_.disk(j).id, believed_[j], inst_.disk(j).goal});
        rec.completed = true;
        at_goal_[j] = true;
        believed_[j] = inst_.disk(j).goal;
      } catch (const Abort&) {
        if (!recoverFromFailure()) {
          report_.corrections.push_back(rec);
          return;
        }
        for (std::size_t f = failures_before; f < report_.failures.size(); ++f) report_.failures[f].recovered = true;
      }
      report_.corrections.push_back(rec);
      look();
    }
  }

  void settle() {
    const double rest = cfg_.rest_speed;
    core_.settle([&](std::size_t i) {
      return world_->diskLinearVelocity(i).norm() < rest && world_->diskAngularVelocity(i).norm() < 10 * rest / s_;
    });
  }

  void finish() {
    report_.model = model_.name;
    report_.sim_time_s = world_->time();
    report_.steps = world_->steps();
    report_.ee_path = ee_path_ / s_;
    report_.base_path = base_path_ / s_;
    std::vector<double> errors;
    bool all_ok = world_->held() < 0;
    for (const Failure& f : report_.failures) all_ok = all_ok && f.recovered;
    for (std::size_t i = 0; i < world_->diskCount(); ++i) {
      const Isometry3d pose = world_->diskPose(i);
      ObjectResult o;
      o.id = inst_.disk(i).id;
      const Vector2d xy = pose.translation().head<2>() / s_;
      o.final = Vector3d(xy.x(), xy.y(), std::atan2(pose.linear()(1, 0), pose.linear()(0, 0)));
      o.goal_error_mm = (xy - inst_.disk(i).goal).norm() * 1000;
      o.disturbed = disturbed_[i];
      o.at_rest = world_->diskLinearVelocity(i).norm() < cfg_.rest_speed;
      // upright on the table top, not on another disk or tipped over
      o.on_table = std::abs(pose.translation().z() - h_ / 2) < 0.002 && pose.linear()(2, 2) > 0.999;
      o.corrections = corrections_[i];
      o.place_adjustments = place_adjustments_[i];
      if (perturb_) {
        o.observed = Vector2d(xy + normal2(observation_rng_, perturb_->observation_mm) / 1000);
        o.observed_goal_error_mm = (*o.observed - inst_.disk(i).goal).norm() * 1000;
      }
      errors.push_back(o.goal_error_mm);
      all_ok = all_ok && std::isfinite(o.goal_error_mm) && o.goal_error_mm <= cfg_.tolerance_mm && o.at_rest && o.on_table;
      report_.objects.push_back(o);
    }
    if (!errors.empty()) {
      report_.max_goal_error_mm = *std::max_element(errors.begin(), errors.end());
      std::vector<double> sorted = errors;
      std::sort(sorted.begin(), sorted.end());
      const std::size_t n = sorted.size();
      report_.median_goal_error_mm = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    }
    report_.success = all_ok;
  }
};

}  // namespace

double worldScaleFor(const tt::Instance& instance, const SimConfig& config) {
  const std::optional<double>& reach = instance.robot().reach;
  if (!config.scale_to_reach || !isMobile(instance) || !reach) return config.world_scale;
  if (!(config.stand_reach > 0)) throw std::invalid_argument("worldScaleFor: stand_reach must be positive");
  return config.stand_reach / *reach;
}

SimConfig scaledFor(const tt::Instance& instance, SimConfig config) {
  config.world_scale = worldScaleFor(instance, config);
  config.scale_to_reach = false;
  return config;
}

SimReport simulatePlan(const tt::Instance& instance, const tt::Plan& plan, const SimConfig& given) {
  const SimConfig config = scaledFor(instance, given);
  if (!(config.world_scale > 0)) throw std::invalid_argument("simulatePlan: world_scale must be positive");
  // a zero or NaN step would never advance the clock (absurd but positive steps diverge instead)
  if (!(config.world.time_step > 0 && std::isfinite(config.world.time_step)))
    throw std::invalid_argument("simulatePlan: world.time_step must be positive and finite");
  for (std::size_t i = 0; i < config.faults.size(); ++i)
    if (config.faults[i].kind == Fault::kPush && instance.indexOf(config.faults[i].object) < 0)
      throw InputError("faults[" + std::to_string(i) + "].object: no object with id " +
                       std::to_string(config.faults[i].object) + " in the instance");
  Episode episode(instance, plan, config);
  SimReport report = episode.run();
  report.faults = config.faults;
  return report;
}

namespace {

Json pair(const Vector2d& v) { return Json{v.x(), v.y()}; }
Json optionalNumber(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

Json perturbationRecordToJson(const PerturbationRecord& p) {
  Json objects = Json::array();
  for (const PerturbationRecord::Object& o : p.objects)
    objects.push_back({{"id", o.id},
                       {"start_offset_mm", pair(o.start_offset_mm)},
                       {"start_attempts", o.start_attempts},
                       {"start_kept_nominal", o.start_kept_nominal},
                       {"friction", optionalNumber(o.friction)},
                       {"mass_scale", optionalNumber(o.mass_scale)}});
  Json grasps = Json::array();
  for (const PerturbationRecord::Grasp& g : p.grasps) grasps.push_back({{"action", g.action}, {"offset_mm", pair(g.offset_mm)}});
  Json stops = Json::array();
  for (const PerturbationRecord::BaseStop& b : p.base_stops)
    stops.push_back({{"action", b.action}, {"error_mm", pair(b.error_mm)}});
  return Json{{"seed", p.seed},
              {"definition", perturbationToJson(p.definition)},
              {"objects", objects},
              {"grasps", grasps},
              {"base_stops", stops}};
}

}  // namespace

Json reportToJson(const SimReport& r) {
  Json objects = Json::array();
  for (const ObjectResult& o : r.objects) {
    objects.push_back({{"id", o.id},
                       {"final", {o.final.x(), o.final.y(), o.final.z()}},
                       {"goal_error_mm", o.goal_error_mm},
                       {"disturbed", o.disturbed},
                       {"at_rest", o.at_rest},
                       {"on_table", o.on_table}});
    if (o.observed) {
      objects.back()["observed"] = {o.observed->x(), o.observed->y()};
      objects.back()["observed_goal_error_mm"] = o.observed_goal_error_mm;
    }
    if (r.observed_by) {
      objects.back()["corrections"] = o.corrections;
      objects.back()["place_adjustments"] = o.place_adjustments;
    }
  }
  Json actions = Json::array();
  for (const ActionResult& a : r.actions)
    actions.push_back({{"index", a.index},
                       {"object", a.object},
                       {"completed", a.completed},
                       {"sim_time_s", a.sim_time_s},
                       {"ee_path_m", a.ee_path},
                       {"base_path_m", a.base_path}});
  Json failures = Json::array();
  for (const Failure& f : r.failures) {
    failures.push_back({{"action", f.action < 0 ? Json(nullptr) : Json(f.action)},
                        {"kind", failureKindName(f.kind)},
                        {"message", f.message}});
    if (r.observed_by) failures.back()["recovered"] = f.recovered;
  }
  Json out{{"type", "tabletop-sim-report"},
              {"robot", r.robot},
              {"model", r.model},
              {"success", r.success},
              {"tolerance_mm", r.tolerance_mm},
              {"max_goal_error_mm", r.max_goal_error_mm},
              {"median_goal_error_mm", r.median_goal_error_mm},
              {"objects", objects},
              {"ee_path_m", r.ee_path},
              {"base_path_m", r.base_path},
              {"model_travel", r.model_travel},
              {"sim_time_s", r.sim_time_s},
              {"wall_time_s", r.wall_time_s},
              {"steps", r.steps},
              {"time_step_s", r.time_step_s},
              {"world_scale", r.world_scale},
              {"actions", actions},
              {"failures", failures}};
  if (r.robot_dynamics != RobotDynamics::kMultibody)
    out["robot_dynamics"] = robotDynamicsName(r.robot_dynamics);
  if (r.stands) {
    out["base_travel_ratio"] = r.model_travel > 0 ? Json(r.base_path / r.model_travel) : Json(nullptr);
    out["base_corners"] = r.base_corners;
    out["base_corner_path_m"] = r.base_corner_path;
    out["model_corners"] = r.model_corners;
    out["model_base_path_m"] = r.model_base_path;
    out["base_path_ratio"] = r.model_base_path > 0 ? Json(r.base_path / r.model_base_path) : Json(nullptr);
  }
  if (r.perturbation) out["perturbation"] = perturbationRecordToJson(*r.perturbation);
  if (!r.faults.empty()) out["faults"] = faultsToJson(r.faults);
  if (r.observed_by) {
    out["closed_loop"] = {{"observe", observeModeName(*r.observed_by)}, {"executed_actions", r.actions.size()}};
    Json corrections = Json::array();
    for (const CorrectionRecord& c : r.corrections)
      corrections.push_back({{"action", c.action < 0 ? Json(nullptr) : Json(c.action)},
                             {"object", c.object},
                             {"observed_error_mm", c.observed_error_mm},
                             {"target", {c.target[0], c.target[1]}},
                             {"completed", c.completed}});
    Json replans = Json::array();
    for (const ReplanRecord& p : r.replans)
      replans.push_back({{"action", p.action},
                         {"reason", p.reason},
                         {"planner", p.planner},
                         {"status", p.status},
                         {"planning_time_s", p.planning_time_s},
                         {"actions", p.actions}});
    out["corrections"] = corrections;
    out["replans"] = replans;
  }
  return out;
}

}  // namespace rearrange::sim
