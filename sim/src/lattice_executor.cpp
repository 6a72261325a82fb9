#include "rearrange/sim/lattice_executor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "episode_core.h"
#include "rearrange/common/input_error.h"
#include "rearrange/lattice/cost.h"
#include "rearrange/sim/motion.h"

namespace rearrange::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::VectorXd;
namespace lat = rearrange::lattice;

constexpr int kMaxToolBuffers = 8;  // beyond this the ring of cups outgrows the flange

using detail::Abort;
using detail::fmt;

std::string objectName(int o) { return "object " + std::to_string(o); }

class LatticeEpisode {
 public:
  LatticeEpisode(const lat::Instance& inst, const lat::Plan& plan, const LatticeSimConfig& cfg)
      : inst_(inst),
        plan_(plan),
        cfg_(cfg),
        tray_(LatticeTray::sized(inst.rows(), inst.cols(), cfg.cell_size)),
        tool_(CupToolDef::forTray(tray_, inst.buffers())),
        core_(cfg, latticeRig(tool_, tray_.width(), cfg.mount), report_.failures) {
    core_.object_name = [](int disk) { return objectName(disk + 1); };
    core_.holder_name = [](int link) { return "cup " + std::to_string(link - cupLink(0)); };
    report_.tolerance_mm = cfg.tolerance_mm;
    report_.cups = tool_.cups;
    report_.cell_size_m = tray_.cell;
    report_.time_step_s = cfg.world.time_step;
    report_.robot_dynamics = cfg.world.robot_dynamics;
    if (perturb_) {
      report_.perturbation = LatticePerturbationRecord{};
      report_.perturbation->definition = *perturb_;
      report_.perturbation->seed = cfg.perturbation_seed;
    }
  }

  LatticeSimReport run() {
    const auto wall_start = std::chrono::steady_clock::now();
    core_.limitWallTime(cfg_.time_limit_s, wall_start);
    build();
    // a 1000 x 1000 tray builds a million bodies: the limit may already be gone
    if (core_.overTime()) {
      core_.timed_out = true;
      report_.failures.push_back({-1, FailureKind::kTimeLimit, timeLimitMessage()});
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
    report_.timed_out = core_.timed_out;
    finish();
    // out of time: no final evidence either (the caller writes nothing)
    if (!report_.timed_out) observe(SimEvent::kEnd);
    report_.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    report_.timing = core_.timing;
    return report_;
  }

 private:
  const lat::Instance& inst_;
  const lat::Plan& plan_;
  const LatticeSimConfig& cfg_;
  const LatticeTray tray_;
  const CupToolDef tool_;
  LatticeSimReport report_;
  detail::EpisodeCore core_;
  // the core's world, posture and state under the names the script uses
  const robots::RobotModel& model_ = core_.model();
  const Isometry3d& base_ = core_.rig().base;
  World* world_ = nullptr;
  VectorXd& q_cmd_ = core_.q_cmd;
  int& op_ = core_.action;
  bool& fatal_ = core_.fatal;
  bool& diverged_ = core_.diverged;
  std::vector<robots::RobotModel> cup_ik_;  // per cup: the arm with its tool at the cup's tip
  std::vector<detail::IkChain> cup_chains_;  // IK of each cup's tip (cup_ik_)
  VectorXd strokes_;    // commanded cup strokes
  double work_z_ = 0;   // [m] retracted cup tips while the arm moves

  std::vector<int> cup_holds_;              // object index held by each cup, -1 when free
  // where the robot believes each held object's centre is in its cup's link frame: where it
  // is, less the grasp miss a perturbation hides
  std::vector<Vector3d> believed_in_link_;
  const Perturbation* perturb_ = cfg_.perturbation ? &*cfg_.perturbation : nullptr;
  Rng grasp_rng_ = perturbationRng(cfg_.perturbation_seed, PerturbationStream::kGraspOffset);
  Rng observation_rng_ = perturbationRng(cfg_.perturbation_seed, PerturbationStream::kObservation);
  std::set<int>& handled_ = core_.handled;  // object indices being picked or placed now
  std::vector<double> rest_motion_;         // [m] each object's largest motion in the final watch

  int cups() const { return tool_.cups; }
  Vector3d above(int cell) const {
    const Vector2d c = tray_.cellCentre(cell);
    return Vector3d(c.x(), c.y(), work_z_);
  }

  void fail(FailureKind kind, const std::string& message, bool fatal) { core_.fail(kind, message, fatal); }

  // --- set-up ---------------------------------------------------------------------------

  void build() {
    for (int j = 0; j < cups(); ++j) cup_ik_.push_back(cupIkModel(tool_, j));
    for (int j = 0; j < cups(); ++j) {
      detail::IkChain c;
      c.model = &cup_ik_[static_cast<std::size_t>(j)];
      c.name = [j](const Vector3d& p) {
        return "cup " + std::to_string(j) + " tip at (" + fmt(p.x()) + ", " + fmt(p.y()) + ", " + fmt(p.z()) + ") m";
      };
      cup_chains_.push_back(c);
    }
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

    TrajectoryLimits& limits = core_.limits;
    limits = core_.jointLimits(0.0);
    // the cups' prismatic joints at the strokes' own limits
    for (int j = kArmJoints; j < model_.dof(); ++j) {
      limits.max_velocity[j] = cfg_.cup_speed;
      limits.max_acceleration[j] = cfg_.cup_acceleration;
    }

    strokes_ = VectorXd::Zero(cups());
    VectorXd q0 = core_.rig().home;
    VectorXd arm;
    FailureKind kind;
    std::string message;
    if (solve(0, above(lat::kRestCell), q0.head(kArmJoints), arm, kind, message)) {
      q0.head(kArmJoints) = arm;
    } else {
      report_.failures.push_back({-1, kind, "start posture over the rest cell: " + message});
      fatal_ = true;
    }
    core_.buildWorld(wd, disks, q0);
    world_ = &core_.world();
    cup_holds_.assign(static_cast<std::size_t>(cups()), -1);
    believed_in_link_.assign(static_cast<std::size_t>(cups()), Vector3d::Zero());
  }

  // --- kinematics -------------------------------------------------------------------------

  // Arm joints that put cup `cup`'s retracted tip at p, pointing down.
  bool solve(int cup, const Vector3d& p, const VectorXd& seed, VectorXd& arm, FailureKind& kind,
             std::string& message) const {
    return core_.solve(cup_chains_[static_cast<std::size_t>(cup)], p, seed, arm, kind, message);
  }

  Isometry3d cupLinkPose(int cup, const VectorXd& q) const {
    return model_.linkPoses(base_, q)[static_cast<std::size_t>(cupLink(cup))];
  }
  // Cup tip (at its current stroke) at posture q.
  Vector3d cupTip(int cup, const VectorXd& q) const {
    return cupLinkPose(cup, q) * Vector3d(0, 0, tool_.cup_length);
  }

  // --- motions ----------------------------------------------------------------------------

  // A straight line of cup's (retracted) tip from where it is commanded to `to`.
  void moveCup(int cup, const Vector3d& to, double speed) {
    follow(core_.straightLine(cup_chains_[static_cast<std::size_t>(cup)], to, speed));
  }

  // Slides one cup to `stroke`; `stop` ends the move early (returns true then).
  bool strokeTo(int cup, double stroke, const std::function<bool()>& stop = {}) {
    VectorXd s = strokes_;
    s[cup] = stroke;
    VectorXd target = q_cmd_;
    target.tail(cups()) = cupJointTargets(s);
    const bool stopped = follow(JointTrajectory({q_cmd_, target}, core_.limits), stop);
    if (!stopped) strokes_ = s;
    return stopped;
  }

  bool follow(const JointTrajectory& traj, const std::function<bool()>& stop = {}) { return core_.follow(traj, stop); }
  void hold(double seconds) { core_.hold(seconds); }
  void observe(SimEvent event) { core_.observe(event); }

  // Holds the measured posture: the motors' tracking lag would otherwise go on pressing.
  void freeze() {
    core_.freeze();
    strokes_ = cupStrokes(q_cmd_.tail(cups()));
  }

  std::string timeLimitMessage() const {
    std::ostringstream ss;
    ss << "the wall-clock time limit of " << cfg_.time_limit_s << " s ran out";
    return ss.str();
  }

  bool held(int index) const { return std::find(cup_holds_.begin(), cup_holds_.end(), index) != cup_holds_.end(); }
  bool cupTouches(int cup, int index) const { return core_.touches(cupLink(cup), index); }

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
    if (o.cell < 1 || o.cell > m) fail(FailureKind::kInvalidOperation, "cell " + std::to_string(o.cell) + " is not in the tray", true);
    if (o.pick == lat::kNoObject && o.place == lat::kNoObject) fail(FailureKind::kInvalidOperation, "neither pick nor place", true);
    for (int obj : {o.pick, o.place})
      if (obj != lat::kNoObject && (obj < 1 || obj > m)) fail(FailureKind::kInvalidOperation, "unknown " + objectName(obj), true);
    const std::string at = " at cell " + std::to_string(o.cell);
    if (o.place != lat::kNoObject) {
      const auto it = std::find(cup_holds_.begin(), cup_holds_.end(), o.place - 1);
      if (it == cup_holds_.end()) fail(FailureKind::kInvalidOperation, objectName(o.place) + " is not held", true);
      r.place_cup = static_cast<int>(it - cup_holds_.begin());
    }
    const int holding = static_cast<int>(std::count_if(cup_holds_.begin(), cup_holds_.end(), [](int i) { return i >= 0; }));
    const int after = holding + (o.pick != lat::kNoObject) - (o.place != lat::kNoObject);
    if (after > inst_.buffers())
      fail(FailureKind::kInvalidOperation, std::to_string(after) + " objects held after the operation, more than the " +
                                    std::to_string(inst_.buffers()) + " buffers", true);
    const std::vector<int> stored = storedIn(o.cell);
    if (o.pick != lat::kNoObject) {
      const auto free = std::find(cup_holds_.begin(), cup_holds_.end(), -1);
      if (free == cup_holds_.end())
        fail(FailureKind::kInvalidOperation, "no free cup for " + objectName(o.pick) + " (all " + std::to_string(cups()) + " hold objects)", true);
      r.pick_cup = static_cast<int>(free - cup_holds_.begin());
      if (stored.size() != 1 || stored.front() != o.pick - 1)
        fail(FailureKind::kWrongObject, "the plan picks " + objectName(o.pick) + at + ", which holds " +
                                 (stored.empty() ? std::string("nothing") : objectName(stored.front() + 1)), true);
    } else if (!stored.empty()) {
      fail(FailureKind::kCellOccupied, "the plan places " + objectName(o.place) + at + ", which holds " + objectName(stored.front() + 1), true);
    }
    // out of reach: nothing moves
    for (int cup : {r.pick_cup, r.place_cup}) {
      if (cup < 0) continue;
      VectorXd arm;
      FailureKind kind;
      std::string message;
      if (!solve(cup, above(o.cell), q_cmd_.head(kArmJoints), arm, kind, message))
        fail(FailureKind::kUnreachable, "cell " + std::to_string(o.cell) + ": " + message, true);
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
    if (!touched) fail(FailureKind::kGraspFailed, "cup " + std::to_string(cup) + " found no object in cell " + std::to_string(cell), true);
    freeze();
    world_->attach(static_cast<std::size_t>(index), cupLink(cup), cupTip(cup, q_cmd_));
    core_.grasped(index, cupLink(cup));
    const Vector3d centre = world_->diskPose(static_cast<std::size_t>(index)).translation();
    // the robot takes the object to be centred under the cup where it aimed
    believed_in_link_[static_cast<std::size_t>(cup)] =
        cupLinkPose(cup, q_cmd_).inverse() * (perturb_ ? Vector3d(centre + miss) : centre);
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
      FailureKind kind;
      std::string message;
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
    core_.released(index);
    cup_holds_[static_cast<std::size_t>(cup)] = -1;
    hold(cfg_.dwell_s);
    strokeTo(cup, 0.0);
    handled_.erase(index);
  }

  void settle() {
    // held objects (after a failure) move with the arm and do not count
    core_.settle([&](std::size_t i) {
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
      core_.stepOnce();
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
    failures.push_back({{"operation", f.action < 0 ? Json(nullptr) : Json(f.action)},
                        {"kind", failureKindName(f.kind)},
                        {"message", f.message}});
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
  if (r.robot_dynamics != RobotDynamics::kMultibody)
    out["robot_dynamics"] = robotDynamicsName(r.robot_dynamics);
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
