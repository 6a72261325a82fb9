#include "rearrange/sim/lattice_executor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "rearrange/common/input_error.h"
#include "rearrange/lattice/cost.h"
#include "rearrange/robots/ik.h"
#include "rearrange/sim/motion.h"
#include "rearrange/sim/trajectory.h"

namespace rearrange::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::VectorXd;
namespace lat = rearrange::lattice;

const Vector3d kDown(0, 0, -1);
constexpr int kMaxToolBuffers = 8;  // beyond this the ring of cups outgrows the flange

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

std::string objectName(int o) { return "object " + std::to_string(o); }

// Thrown inside an episode to end it; the failure is already recorded.
struct Abort {};

class LatticeEpisode {
 public:
  LatticeEpisode(const lat::Instance& inst, const lat::Plan& plan, const LatticeSimConfig& cfg)
      : inst_(inst), plan_(plan), cfg_(cfg) {
    tray_ = LatticeTray::sized(inst.rows(), inst.cols(), cfg.cell_size);
    tool_ = CupToolDef::forTray(tray_, inst.buffers());
    report_.tolerance_mm = cfg.tolerance_mm;
    report_.cups = tool_.cups;
    report_.cell_size_m = tray_.cell;
    report_.time_step_s = cfg.world.time_step;
    if (perturb_) {
      report_.perturbation = LatticePerturbationRecord{};
      report_.perturbation->definition = *perturb_;
      report_.perturbation->seed = cfg.perturbation_seed;
    }
  }

  LatticeSimReport run() {
    wall_start_ = std::chrono::steady_clock::now();
    build();
    // a 1000 x 1000 tray builds a million bodies: the limit may already be gone
    if (overTime()) {
      report_.timed_out = true;
      report_.failures.push_back({-1, "time_limit", timeLimitMessage()});
      fatal_ = diverged_ = true;
    }
    observe(SimEvent::kStart);
    for (std::size_t i = 0; i < plan_.operations.size() && !fatal_; ++i) {
      op_ = static_cast<int>(i);
      const lat::Operation& o = plan_.operations[i];
      OperationResult r;
      r.index = op_;
      r.cell = o.cell;
      r.pick = o.pick;
      r.place = o.place;
      const double t0 = world_->time();
      try {
        execute(o, r);
        r.completed = true;
      } catch (const Abort&) {
      }
      r.sim_time_s = world_->time() - t0;
      report_.operations.push_back(r);
      if (r.completed) observe(SimEvent::kPlaced);
    }
    op_ = -1;
    try {
      // back to the rest cell, then let everything come to rest
      if (!fatal_) moveCup(0, above(lat::kRestCell), cfg_.tool_speed);
    } catch (const Abort&) {
    }
    try {
      if (!diverged_) settle();
      if (!diverged_) watchRest();
    } catch (const Abort&) {
    }
    finish();
    // out of time: no final evidence either (the caller writes nothing)
    if (!report_.timed_out) observe(SimEvent::kEnd);
    report_.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
    return report_;
  }

 private:
  const lat::Instance& inst_;
  const lat::Plan& plan_;
  const LatticeSimConfig& cfg_;
  LatticeTray tray_;
  CupToolDef tool_;
  robots::RobotModel model_;
  std::vector<robots::RobotModel> cup_ik_;  // per cup: the arm with its tool at the cup's tip
  Isometry3d base_ = Isometry3d::Identity();
  std::unique_ptr<World> world_;
  TrajectoryLimits limits_;
  VectorXd q_cmd_;      // commanded joints
  VectorXd strokes_;    // commanded cup strokes
  double work_z_ = 0;   // [m] retracted cup tips while the arm moves
  LatticeSimReport report_;

  std::chrono::steady_clock::time_point wall_start_;
  int op_ = -1;
  long observe_every_ = static_cast<long>(std::lround(cfg_.observer_period_s / cfg_.world.time_step));
  bool fatal_ = false, diverged_ = false;
  std::vector<int> cup_holds_;              // object index held by each cup, -1 when free
  std::vector<Vector3d> grasp_in_link_;     // held object's centre in its cup's link frame
  // where the robot believes it is: grasp_in_link_ less the grasp miss a perturbation hides
  std::vector<Vector3d> believed_in_link_;
  const Perturbation* perturb_ = cfg_.perturbation ? &*cfg_.perturbation : nullptr;
  Rng grasp_rng_ = perturbationRng(cfg_.perturbation_seed, PerturbationStream::kGraspOffset);
  Rng observation_rng_ = perturbationRng(cfg_.perturbation_seed, PerturbationStream::kObservation);
  std::set<int> handled_;                   // object indices being picked or placed now
  std::set<std::pair<int, int>> touched_;   // (operation, object) collisions already reported
  std::vector<double> rest_motion_;         // [m] each object's largest motion in the final watch

  int cups() const { return tool_.cups; }
  Vector3d above(int cell) const {
    const Vector2d c = tray_.cellCentre(cell);
    return Vector3d(c.x(), c.y(), work_z_);
  }

  void fail(const std::string& kind, const std::string& message, bool fatal) {
    report_.failures.push_back({op_, kind, message});
    if (fatal) {
      fatal_ = true;
      throw Abort{};
    }
  }

  // --- set-up ---------------------------------------------------------------------------

  void build() {
    model_ = latticeArm(tool_);
    for (int j = 0; j < cups(); ++j) cup_ik_.push_back(cupIkModel(tool_, j));
    base_ = robots::stationaryBasePose(tray_.width(), cfg_.mount);
    WorldDef wd = cfg_.world;
    wd.table_width = tray_.width();
    wd.table_depth = tray_.depth();
    wd.disk_height = tray_.object_height;
    wd.walls = tray_.walls();
    wd.objects_start_asleep = true;  // a 100 x 100 tray steps in milliseconds until touched
    // object o is disk o - 1
    std::vector<DiskDef> disks;
    for (int o = 1; o <= inst_.cells(); ++o) disks.push_back({tray_.object_radius, tray_.cellCentre(inst_.startCell(o))});
    work_z_ = tray_.object_height + tool_.stroke;

    const int n = model_.dof();
    limits_.max_velocity = VectorXd(n);
    limits_.max_acceleration = VectorXd(n);
    for (int j = 0; j < n; ++j) {
      const bool arm = j < kArmJoints;
      limits_.max_velocity[j] = arm ? model_.joints[static_cast<std::size_t>(j)].max_velocity * cfg_.joint_speed_fraction
                                    : cfg_.cup_speed;
      limits_.max_acceleration[j] = arm ? cfg_.joint_acceleration : cfg_.cup_acceleration;
    }
    limits_.max_tool_acceleration = 2.0;

    strokes_ = VectorXd::Zero(cups());
    VectorXd q0 = VectorXd::Zero(n);
    q0.head(kArmJoints) = robots::kr5Home(0.0);
    VectorXd arm;
    std::string kind, message;
    if (solve(0, above(lat::kRestCell), q0.head(kArmJoints), arm, kind, message)) {
      q0.head(kArmJoints) = arm;
    } else {
      report_.failures.push_back({-1, kind, "start posture over the rest cell: " + message});
      fatal_ = true;
    }
    world_ = std::make_unique<World>(wd, disks, model_, base_, q0);
    q_cmd_ = q0;
    cup_holds_.assign(static_cast<std::size_t>(cups()), -1);
    grasp_in_link_.assign(static_cast<std::size_t>(cups()), Vector3d::Zero());
    believed_in_link_ = grasp_in_link_;
  }

  // --- kinematics -------------------------------------------------------------------------

  // Arm joints that put cup `cup`'s retracted tip at p, pointing down.
  bool solve(int cup, const Vector3d& p, const VectorXd& seed, VectorXd& arm, std::string& kind,
             std::string& message) const {
    const robots::RobotModel& m = cup_ik_[static_cast<std::size_t>(cup)];
    const Vector3d local = (base_ * m.joints[0].origin).inverse() * p;
    robots::IkOptions o;
    o.restarts = robots::kr5IkStarts(std::atan2(local.y(), local.x()));
    const robots::IkResult r = robots::solveIk(m, base_, p, kDown, seed, o);
    arm = r.q;
    if (r.ok) return true;
    kind = r.position_error > 0.005 ? "unreachable" : "ik_failed";
    message = "cup " + std::to_string(cup) + " tip at (" + fmt(p.x()) + ", " + fmt(p.y()) + ", " + fmt(p.z()) +
              ") m: best IK error " + fmt(r.position_error * 1000) + " mm after " + std::to_string(r.starts) + " starts";
    return false;
  }

  Isometry3d cupLinkPose(int cup, const VectorXd& q) const {
    return model_.linkPoses(base_, q)[static_cast<std::size_t>(cupLink(cup))];
  }
  // Cup tip (at its current stroke) at posture q.
  Vector3d cupTip(int cup, const VectorXd& q) const {
    return cupLinkPose(cup, q) * Vector3d(0, 0, tool_.cup_length);
  }
  // Where cup's held object's centre is at posture q, by the model.
  Vector3d heldCentre(int cup, const VectorXd& q) const {
    return cupLinkPose(cup, q) * grasp_in_link_[static_cast<std::size_t>(cup)];
  }

  // --- motions ----------------------------------------------------------------------------

  // A straight line of cup's (retracted) tip from where it is commanded to `to`.
  void moveCup(int cup, const Vector3d& to, double speed) {
    const Vector3d from = cup_ik_[static_cast<std::size_t>(cup)].toolPose(base_, q_cmd_.head(kArmJoints)).translation();
    const int n = std::max(1, static_cast<int>(std::ceil((to - from).norm() / cfg_.waypoint_spacing)));
    std::vector<VectorXd> qs{q_cmd_};
    std::vector<Vector3d> xs{from};
    VectorXd arm = q_cmd_.head(kArmJoints);
    for (int k = 1; k <= n; ++k) {
      const Vector3d p = from + (to - from) * (static_cast<double>(k) / n);
      std::string kind, message;
      if (!solve(cup, p, arm, arm, kind, message)) fail(kind, message, true);
      VectorXd q = q_cmd_;
      q.head(kArmJoints) = arm;
      qs.push_back(q);
      xs.push_back(p);
    }
    TrajectoryLimits lim = limits_;
    lim.max_tool_speed = speed;
    follow(JointTrajectory(qs, lim, xs));
  }

  // Slides one cup to `stroke`; `stop` ends the move early (returns true then).
  bool strokeTo(int cup, double stroke, const std::function<bool()>& stop = {}) {
    VectorXd s = strokes_;
    s[cup] = stroke;
    VectorXd target = q_cmd_;
    target.tail(cups()) = cupJointTargets(s);
    const bool stopped = follow(JointTrajectory({q_cmd_, target}, limits_), stop);
    if (!stopped) strokes_ = s;
    return stopped;
  }

  bool follow(const JointTrajectory& traj, const std::function<bool()>& stop = {}) {
    return followTrajectory(*world_, traj, q_cmd_, [this] { stepOnce(); }, stop);
  }

  void hold(double seconds) { holdPosture(*world_, q_cmd_, seconds, [this] { stepOnce(); }); }

  // Holds the measured posture: the motors' tracking lag would otherwise go on pressing.
  void freeze() {
    q_cmd_ = world_->jointPositions();
    strokes_ = cupStrokes(q_cmd_.tail(cups()));
    world_->setJointTargets(q_cmd_, VectorXd::Zero(q_cmd_.size()));
  }

  bool overTime() const {
    return cfg_.time_limit_s > 0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count() >
               cfg_.time_limit_s;
  }
  std::string timeLimitMessage() const {
    std::ostringstream ss;
    ss << "the wall-clock time limit of " << cfg_.time_limit_s << " s ran out";
    return ss.str();
  }

  void stepOnce() {
    // one clock read per step is nothing beside a Bullet step; settling and the final watch
    // step too, so they end at once after the limit
    if (report_.timed_out) {
      diverged_ = true;  // skip settling
      throw Abort{};
    }
    if (overTime()) {
      report_.timed_out = true;
      diverged_ = true;
      fail("time_limit", timeLimitMessage(), true);
    }
    world_->step();
    monitor();
    if (cfg_.observer && observe_every_ > 0 && world_->steps() % observe_every_ == 0) observe(SimEvent::kStep);
  }

  void observe(SimEvent event) {
    if (cfg_.observer) cfg_.observer(event, op_, *world_);
  }

  bool held(int index) const { return std::find(cup_holds_.begin(), cup_holds_.end(), index) != cup_holds_.end(); }

  void monitor() {
    const VectorXd q = world_->jointPositions();
    if (!q.allFinite()) {
      diverged_ = true;
      fail("physics_diverged", "joint positions are not finite at t = " + fmt(world_->time()) + " s", true);
    }
    for (std::size_t i = 0; i < world_->diskCount(); ++i) {
      const Vector3d p = world_->diskPose(i).translation();
      if (!p.allFinite() || world_->diskLinearVelocity(i).norm() > 20.0) {
        diverged_ = true;
        fail("physics_diverged", objectName(static_cast<int>(i) + 1) + " state blew up at t = " + fmt(world_->time()) + " s",
             true);
      }
    }
    for (int c = 0; c < cups(); ++c) {
      const int i = cup_holds_[static_cast<std::size_t>(c)];
      if (i < 0) continue;
      const Vector3d p = world_->diskPose(static_cast<std::size_t>(i)).translation();
      if ((p - heldCentre(c, q)).norm() > 0.005)
        fail("object_dropped", objectName(i + 1) + " left cup " + std::to_string(c), true);
    }
    // the robot, or an object it holds, touching a stored object it is not handling
    for (const Contact& c : world_->contacts(-cfg_.contact_depth)) {
      int other = -1;
      std::string who;
      for (int side = 0; side < 2 && other < 0; ++side) {
        const Contact::Kind me = side ? c.b_kind : c.a_kind, them = side ? c.a_kind : c.b_kind;
        const int mine = side ? c.b : c.a, theirs = side ? c.a : c.b;
        if (them != Contact::kDisk || held(theirs)) continue;
        if (me == Contact::kRobot) {
          other = theirs;
          who = "the robot (" + model_.links[static_cast<std::size_t>(mine)].name + ")";
        } else if (me == Contact::kDisk && held(mine)) {
          other = theirs;
          who = "held " + objectName(mine + 1);
        }
      }
      if (other < 0 || handled_.count(other)) continue;
      if (!touched_.insert({op_, other}).second) continue;
      fail("collision", who + " touched " + objectName(other + 1), false);
    }
  }

  bool cupTouches(int cup, int index) const {
    for (const Contact& c : world_->contacts(0.0)) {
      if (c.a_kind == Contact::kRobot && c.b_kind == Contact::kDisk && c.a == cupLink(cup) && c.b == index) return true;
      if (c.b_kind == Contact::kRobot && c.a_kind == Contact::kDisk && c.b == cupLink(cup) && c.a == index) return true;
    }
    return false;
  }

  // Object indices whose centre lies in the cell's square and that no cup holds.
  std::vector<int> storedIn(int cell) const {
    std::vector<int> out;
    for (std::size_t i = 0; i < world_->diskCount(); ++i)
      if (!held(static_cast<int>(i)) && tray_.cellAt(world_->diskPose(i).translation().head<2>()) == cell)
        out.push_back(static_cast<int>(i));
    return out;
  }

  // --- one operation ----------------------------------------------------------------------

  void execute(const lat::Operation& o, OperationResult& r) {
    const int m = inst_.cells();
    if (o.cell < 1 || o.cell > m) fail("invalid_operation", "cell " + std::to_string(o.cell) + " is not in the tray", true);
    if (o.pick == lat::kNoObject && o.place == lat::kNoObject) fail("invalid_operation", "neither pick nor place", true);
    for (int obj : {o.pick, o.place})
      if (obj != lat::kNoObject && (obj < 1 || obj > m)) fail("invalid_operation", "unknown " + objectName(obj), true);
    const std::string at = " at cell " + std::to_string(o.cell);
    if (o.place != lat::kNoObject) {
      const auto it = std::find(cup_holds_.begin(), cup_holds_.end(), o.place - 1);
      if (it == cup_holds_.end()) fail("invalid_operation", objectName(o.place) + " is not held", true);
      r.place_cup = static_cast<int>(it - cup_holds_.begin());
    }
    const int holding = static_cast<int>(std::count_if(cup_holds_.begin(), cup_holds_.end(), [](int i) { return i >= 0; }));
    const int after = holding + (o.pick != lat::kNoObject) - (o.place != lat::kNoObject);
    if (after > inst_.buffers())
      fail("invalid_operation", std::to_string(after) + " objects held after the operation, more than the " +
                                    std::to_string(inst_.buffers()) + " buffers", true);
    const std::vector<int> stored = storedIn(o.cell);
    if (o.pick != lat::kNoObject) {
      const auto free = std::find(cup_holds_.begin(), cup_holds_.end(), -1);
      if (free == cup_holds_.end())
        fail("invalid_operation", "no free cup for " + objectName(o.pick) + " (all " + std::to_string(cups()) + " hold objects)", true);
      r.pick_cup = static_cast<int>(free - cup_holds_.begin());
      if (stored.size() != 1 || stored.front() != o.pick - 1)
        fail("wrong_object", "the plan picks " + objectName(o.pick) + at + ", which holds " +
                                 (stored.empty() ? std::string("nothing") : objectName(stored.front() + 1)), true);
    } else if (!stored.empty()) {
      fail("cell_occupied", "the plan places " + objectName(o.place) + at + ", which holds " + objectName(stored.front() + 1), true);
    }
    // out of reach: nothing moves
    for (int cup : {r.pick_cup, r.place_cup}) {
      if (cup < 0) continue;
      VectorXd arm;
      std::string kind, message;
      if (!solve(cup, above(o.cell), q_cmd_.head(kArmJoints), arm, kind, message))
        fail("unreachable", "cell " + std::to_string(o.cell) + ": " + message, true);
    }
    if (o.pick != lat::kNoObject) pick(r.pick_cup, o.pick - 1, o.cell);
    if (o.place != lat::kNoObject) place(r.place_cup, o.place - 1, o.cell);
  }

  void pick(int cup, int index, int cell) {
    // perturbed: the cup misses the cell centre it aims at by a drawn offset
    Vector3d miss = Vector3d::Zero();
    if (perturb_ && perturb_->grasp_offset_mm > 0) {
      const Vector2d m = normal2(grasp_rng_, perturb_->grasp_offset_mm) / 1000;
      report_.perturbation->grasps.push_back({op_, cup, m * 1000});
      miss << m, 0;
    }
    moveCup(cup, perturb_ ? Vector3d(above(cell) + miss) : above(cell), cfg_.tool_speed);
    handled_.insert(index);
    // lower the cup until it touches the object; 4 mm past the expected top ends the search
    const bool touched = strokeTo(cup, tool_.stroke + 0.004, [&] { return cupTouches(cup, index); });
    if (!touched) fail("grasp_failed", "cup " + std::to_string(cup) + " found no object in cell " + std::to_string(cell), true);
    freeze();
    world_->attach(static_cast<std::size_t>(index), cupLink(cup), cupTip(cup, q_cmd_));
    const Vector3d centre = world_->diskPose(static_cast<std::size_t>(index)).translation();
    grasp_in_link_[static_cast<std::size_t>(cup)] = cupLinkPose(cup, q_cmd_).inverse() * centre;
    // the robot takes the object to be centred under the cup where it aimed
    believed_in_link_[static_cast<std::size_t>(cup)] =
        perturb_ ? Vector3d(cupLinkPose(cup, q_cmd_).inverse() * (centre + miss)) : grasp_in_link_[static_cast<std::size_t>(cup)];
    cup_holds_[static_cast<std::size_t>(cup)] = index;
    hold(cfg_.dwell_s);
    strokeTo(cup, 0.0);
    handled_.erase(index);
  }

  // Where the robot believes cup's held object's centre is at posture q.
  Vector3d believedCentre(int cup, const VectorXd& q) const {
    return cupLinkPose(cup, q) * believed_in_link_[static_cast<std::size_t>(cup)];
  }
  // Horizontal offset from cup's tip to its held object's centre at posture q, as believed.
  Vector2d heldOffset(int cup, const VectorXd& q) const { return (believedCentre(cup, q) - cupTip(cup, q)).head<2>(); }

  void place(int cup, int index, int cell) {
    const Vector3d centre = above(cell);
    // the offset turns with the tool about its axis, which IK leaves free: take it at the
    // posture over the cell, found in two rounds
    Vector2d offset = heldOffset(cup, q_cmd_);
    for (int round = 0; round < 2; ++round) {
      VectorXd arm;
      std::string kind, message;
      if (solve(cup, centre - Vector3d(offset.x(), offset.y(), 0), q_cmd_.head(kArmJoints), arm, kind, message)) {
        VectorXd q = q_cmd_;
        q.head(kArmJoints) = arm;
        offset = heldOffset(cup, q);
      }
    }
    moveCup(cup, centre - Vector3d(offset.x(), offset.y(), 0), cfg_.tool_speed);
    // the motors hold the arm a little off its command: shift the command by the measured
    // error of the object's centre over the cell, as an outer loop on the encoders would
    for (int round = 0; round < 2; ++round) {
      hold(cfg_.dwell_s / 2);
      const Vector2d error = centre.head<2>() - believedCentre(cup, world_->jointPositions()).head<2>();
      if (error.norm() < 1e-5) break;
      const Vector3d tip = cup_ik_[static_cast<std::size_t>(cup)].toolPose(base_, q_cmd_.head(kArmJoints)).translation();
      moveCup(cup, tip + Vector3d(error.x(), error.y(), 0), cfg_.fine_tool_speed);
    }
    // lower until the object's bottom is 0.5 mm above the floor
    handled_.insert(index);
    const double drop = believedCentre(cup, q_cmd_).z() - (tray_.object_height / 2 + 0.0005);
    strokeTo(cup, strokes_[cup] + drop);
    hold(cfg_.dwell_s);
    world_->release(static_cast<std::size_t>(index));
    cup_holds_[static_cast<std::size_t>(cup)] = -1;
    hold(cfg_.dwell_s);
    strokeTo(cup, 0.0);
    handled_.erase(index);
  }

  void settle() {
    // held objects (after a failure) move with the arm and do not count
    settleDisks(*world_, q_cmd_, cfg_.settle_max_s, [this] { stepOnce(); }, [&](std::size_t i) {
      return held(static_cast<int>(i)) ||
             (world_->diskLinearVelocity(i).norm() < cfg_.rest_speed && world_->diskAngularVelocity(i).norm() < 0.1);
    });
  }

  // "At rest" is judged by motion over a last quarter second, not by one step's velocity: a
  // cylinder on the floor can rock in a tiny limit cycle (micrometres, at times 8 mm/s for a step).
  void watchRest() {
    std::vector<Vector3d> start;
    for (std::size_t i = 0; i < world_->diskCount(); ++i) start.push_back(world_->diskPose(i).translation());
    rest_motion_.assign(world_->diskCount(), 0.0);
    holdPosture(*world_, q_cmd_, 0.25, [&] {
      stepOnce();
      for (std::size_t i = 0; i < world_->diskCount(); ++i)
        rest_motion_[i] = std::max(rest_motion_[i], (world_->diskPose(i).translation() - start[i]).norm());
    });
  }

  void finish() {
    report_.model = model_.name;
    report_.sim_time_s = world_->time();
    report_.steps = world_->steps();
    bool ok = report_.failures.empty() && world_->held() < 0 && report_.operations.size() == plan_.operations.size();
    for (const OperationResult& r : report_.operations) ok = ok && r.completed;
    // objects by the cell their centre lies in (held ones are in none)
    std::map<int, std::vector<int>> in_cell;
    for (std::size_t i = 0; i < world_->diskCount(); ++i) {
      const Vector2d xy = world_->diskPose(i).translation().head<2>();
      if (!held(static_cast<int>(i))) in_cell[tray_.cellAt(xy)].push_back(static_cast<int>(i));
    }
    for (int c = 1; c <= inst_.cells(); ++c) {
      CellResult cr;
      cr.cell = c;
      cr.expected = inst_.goalObject(c);
      const std::vector<int>& here = in_cell[c];
      if (!here.empty()) {
        const auto i = static_cast<std::size_t>(here.front());
        const Isometry3d pose = world_->diskPose(i);
        cr.found = here.front() + 1;
        cr.position_error_mm = (pose.translation().head<2>() - tray_.cellCentre(c)).norm() * 1000;
        cr.upright = std::abs(pose.translation().z() - tray_.object_height / 2) < 0.002 && pose.linear()(2, 2) > 0.999;
        cr.at_rest = i < rest_motion_.size() && rest_motion_[i] < cfg_.rest_motion;
        cr.correct = here.size() == 1 && cr.found == cr.expected && cr.position_error_mm <= cfg_.tolerance_mm &&
                     cr.upright && cr.at_rest;
        report_.max_position_error_mm = std::max(report_.max_position_error_mm, cr.position_error_mm);
        if (perturb_) {
          const Vector2d seen = pose.translation().head<2>() + normal2(observation_rng_, perturb_->observation_mm) / 1000;
          cr.observed_position_error_mm = (seen - tray_.cellCentre(c)).norm() * 1000;
        }
      }
      ok = ok && cr.correct;
      report_.cells.push_back(cr);
    }
    report_.success = ok;
  }
};

Json objectOrNull(int o) { return o == lat::kNoObject ? Json(nullptr) : Json(o); }

}  // namespace

LatticeSimReport simulateLatticePlan(const lat::Instance& instance, const lat::Plan& plan, const LatticeSimConfig& config) {
  if (instance.buffers() > kMaxToolBuffers)
    throw InputError("buffers: the simulated cup tool has at most " + std::to_string(kMaxToolBuffers) +
                     " buffers, got " + std::to_string(instance.buffers()));
  if (config.cell_size < 0) throw InputError("--cell-size: must be positive");
  LatticeEpisode episode(instance, plan, config);
  return episode.run();
}

Json latticeReportToJson(const LatticeSimReport& r) {
  Json cells = Json::array();
  for (const CellResult& c : r.cells)
    cells.push_back({{"cell", c.cell},
                     {"expected", c.expected},
                     {"found", objectOrNull(c.found)},
                     {"position_error_mm", c.found == lat::kNoObject ? Json(nullptr) : Json(c.position_error_mm)},
                     {"upright", c.upright},
                     {"at_rest", c.at_rest},
                     {"correct", c.correct}});
  for (std::size_t i = 0; i < r.cells.size(); ++i)
    if (r.cells[i].observed_position_error_mm) cells[i]["observed_position_error_mm"] = *r.cells[i].observed_position_error_mm;
  Json ops = Json::array();
  for (const OperationResult& o : r.operations)
    ops.push_back({{"index", o.index},
                   {"cell", o.cell},
                   {"pick", objectOrNull(o.pick)},
                   {"place", objectOrNull(o.place)},
                   {"pick_cup", o.pick_cup < 0 ? Json(nullptr) : Json(o.pick_cup)},
                   {"place_cup", o.place_cup < 0 ? Json(nullptr) : Json(o.place_cup)},
                   {"completed", o.completed},
                   {"sim_time_s", o.sim_time_s}});
  Json failures = Json::array();
  for (const LatticeFailure& f : r.failures)
    failures.push_back({{"operation", f.operation < 0 ? Json(nullptr) : Json(f.operation)}, {"kind", f.kind}, {"message", f.message}});
  int correct = 0;
  for (const CellResult& c : r.cells) correct += c.correct ? 1 : 0;
  Json out{{"type", "lattice-sim-report"},
              {"model", r.model},
              {"success", r.success},
              {"tolerance_mm", r.tolerance_mm},
              {"cups", r.cups},
              {"cell_size_m", r.cell_size_m},
              {"correct_cells", correct},
              {"max_position_error_mm", r.max_position_error_mm},
              {"cells", cells},
              {"operations", ops},
              {"sim_time_s", r.sim_time_s},
              {"wall_time_s", r.wall_time_s},
              {"steps", r.steps},
              {"time_step_s", r.time_step_s},
              {"failures", failures}};
  if (r.perturbation) {
    Json grasps = Json::array();
    for (const LatticePerturbationRecord::Grasp& g : r.perturbation->grasps)
      grasps.push_back({{"operation", g.operation}, {"cup", g.cup}, {"offset_mm", {g.offset_mm.x(), g.offset_mm.y()}}});
    Json definition = perturbationToJson(r.perturbation->definition);
    for (const char* key : {"start_pose_mm", "base_pose_mm", "friction", "mass_scale"}) definition.erase(key);
    out["perturbation"] = {{"seed", r.perturbation->seed}, {"definition", definition}, {"grasps", grasps}};
  }
  return out;
}

}  // namespace rearrange::sim
