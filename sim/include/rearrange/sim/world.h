#pragma once
// One Bullet episode world (double precision): a static table, disks as dynamic cylinders, a
// robot and a suction cup that holds one disk with a fixed constraint. The robot is either a
// btMultiBody whose joints are driven by motors (RobotDynamics::kMultibody, the default), or a
// chain of kinematic bodies put at the forward kinematics of the commanded joint positions
// every step (kKinematic: a position-controlled arm that tracks its trajectory exactly and
// pushes what it touches with infinite mass; several times faster, see README's benchmarks). Build
// a fresh World for every episode: with a fixed insertion order and deterministic pair handling,
// two episodes are bit-identical.
//
// Frames: the world frame is the table frame scaled to metres (x, y on the table, z up), the
// table top at z = 0. Callers scale instances before they get here (see executor.h).
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "rearrange/robots/model.h"

namespace rearrange::sim {

// A static box beside the table (walls of a tray): it collides with disks, as the table does.
struct StaticBox {
  Eigen::Vector3d centre{0, 0, 0};  // [m] world frame
  Eigen::Vector3d size{0, 0, 0};    // [m] full extents along x, y, z
};

// How the robot moves in the world (WorldDef::robot_dynamics).
enum class RobotDynamics {
  kMultibody,  // a btMultiBody, joint motors track the targets (tracking lag, finite effort)
  kKinematic,  // kinematic link bodies at the targets' forward kinematics, no lag, no motors
};
const char* robotDynamicsName(RobotDynamics d);  // "multibody" | "kinematic"
// The mode of a name; throws std::invalid_argument naming `field` for any other name.
RobotDynamics robotDynamicsFromName(const std::string& name, const std::string& field);

struct WorldDef {
  double time_step = 1.0 / 240.0;   // [s], fixed
  double gravity = 9.81;            // [m/s^2]
  double table_width = 0.4;         // [m] x extent
  double table_depth = 0.4;         // [m] y extent
  double table_thickness = 0.03;    // [m]
  double table_friction = 0.5;
  double disk_height = 0.016;       // [m]
  double disk_density = 700.0;      // [kg/m^3], hard wood
  double disk_friction = 0.5;       // wood on wood
  double motor_kp = 0.3;            // position gain of the joint motors (fraction per step)
  double motor_kd = 1.0;            // velocity gain
  double collision_margin = 0.0005; // [m] of the robot's hulls
  double broadphase_padding = 0.001; // [m] added to every body's box for the broadphase
  double broadphase_margin = 0.002;  // [m] and this more once the body has moved
  std::vector<StaticBox> walls;      // added after the table, reported as the table in contacts
  // Objects start asleep: Bullet skips pairs of sleeping bodies, so a resting object costs
  // nothing per step until something touches it and wakes its island. The lattice executor's
  // trays (up to 10^4 objects) need it; the tabletop scenes keep the settling they were tuned on.
  bool objects_start_asleep = false;
  RobotDynamics robot_dynamics = RobotDynamics::kMultibody;
};

struct DiskDef {
  double radius = 0.02;  // [m]
  Eigen::Vector2d xy{0, 0};
  double friction = -1;    // negative: WorldDef::disk_friction
  double mass_scale = 1;   // factor on the mass from WorldDef::disk_density (inertia alike)
};

// A contact between two bodies of the scene (penetration or touch).
struct Contact {
  enum Kind { kTable, kDisk, kRobot, kPedestal };
  Kind a_kind, b_kind;
  int a, b;  // disk index or robot link index (links of the RobotModel), -1 for the table
  double distance = 0;  // [m], <= 0
};

class World {
 public:
  World(const WorldDef& def, const std::vector<DiskDef>& disks, const robots::RobotModel& robot,
        const Eigen::Isometry3d& robot_base, const Eigen::VectorXd& q0);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // One fixed step; joint motors track (q, qd) set by setJointTargets (kinematic: the links
  // are put at q's forward kinematics at the start of the step, Bullet derives their velocity).
  void step();
  void setJointTargets(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);

  double time() const { return static_cast<double>(steps_) * def_.time_step; }
  long steps() const { return steps_; }
  const WorldDef& definition() const { return def_; }
  const robots::RobotModel& robot() const { return robot_; }
  const Eigen::Isometry3d& robotBase() const { return base_; }

  // Measured joint state (kinematic: the commanded state the last step put the links at).
  Eigen::VectorXd jointPositions() const;
  Eigen::VectorXd jointVelocities() const;
  // Every link's frame (RobotModel::linkPoses) at the measured joint positions; the kinematic
  // robot's from the step that put the links there, the multibody's computed on each call.
  std::vector<Eigen::Isometry3d> linkPoses() const;
  // Tool centre point from the measured joint positions (the model's forward kinematics).
  Eigen::Isometry3d toolPose() const;

  std::size_t diskCount() const { return disk_count_; }
  Eigen::Isometry3d diskPose(std::size_t i) const;  // centre of the cylinder
  Eigen::Vector3d diskLinearVelocity(std::size_t i) const;
  Eigen::Vector3d diskAngularVelocity(std::size_t i) const;
  // Bullet put disk i's island to sleep (at rest for 2 s with nothing awake near it): it then
  // costs no collision or solver work until something comes close.
  bool diskSleeping(std::size_t i) const;
  // Puts disk i, not held, at rest at this horizontal world position (a provoked fault: the
  // object pushed away between two actions) and wakes it.
  void moveDisk(std::size_t i, const Eigen::Vector2d& xy);

  // Suction: a fixed constraint between the tool link and disk i at their current relative
  // pose; collisions between the two are switched off while held.
  void attach(std::size_t i);
  // The same for any robot link (index into the RobotModel's links) with the constraint's pivot
  // at a world point, e.g. the tip of one of several cups. A link holds one disk at a time, and
  // several links may hold disks at once.
  void attach(std::size_t i, int link, const Eigen::Vector3d& pivot);
  void release();               // every held disk
  void release(std::size_t i);  // disk i, if held
  int held() const;             // the first held disk, -1 when none
  int heldBy(int link) const;   // the disk that link holds, -1 when none

  // Contacts with negative or zero distance now, in a fixed order.
  std::vector<Contact> contacts(double max_distance = 0.0) const;

 private:
  struct Impl;
  bool kinematic() const;
  void buildMultibodyRobot(const Eigen::VectorXd& q0);
  void buildKinematicRobot(const Eigen::VectorXd& q0);
  void attachKinematic(std::size_t i, int model_link, const Eigen::Vector3d& pivot);
  WorldDef def_;
  robots::RobotModel robot_;
  Eigen::Isometry3d base_;
  std::unique_ptr<Impl> impl_;
  std::size_t disk_count_ = 0;
  std::vector<std::pair<int, int>> held_;  // (link, disk) in attach order
  long steps_ = 0;
};

}  // namespace rearrange::sim
