#pragma once
// A serial robot: links joined by one-degree-of-freedom joints, read from URDF (fixed joints
// merged into their parent link) or assembled in code. Frames follow URDF: a link's frame is the
// frame of the joint that moves it, and joint i moves links[i + 1] relative to links[i].
// links[0] is the root, placed in the world by a base pose. Lengths in metres, angles in radians.
//
// This is what physics (sim/) builds its btMultiBody from and what a renderer draws: world
// poses of every link frame come from linkPoses(), and each link lists its visuals with mesh
// paths and their poses in the link frame.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rearrange::robots {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::VectorXd;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

enum class GeometryKind { kMesh, kBox, kCylinder, kSphere };

struct Geometry {
  GeometryKind kind = GeometryKind::kBox;
  std::string mesh_path;                       // absolute path (kMesh)
  Vector3d mesh_scale{1, 1, 1};                // (kMesh)
  Vector3d box_size{0, 0, 0};                  // full extents (kBox)
  double radius = 0;                           // kCylinder (axis = local z), kSphere
  double length = 0;                           // kCylinder, along local z
  Isometry3d origin = Isometry3d::Identity();  // pose in the link frame
  Eigen::Vector4d rgba{0.8, 0.8, 0.8, 1.0};    // visuals only
};

struct Inertial {
  double mass = 0;                                      // [kg]
  Vector3d com = Vector3d::Zero();                      // centre of mass in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();    // about com, link-frame axes [kg m^2]
};

struct Link {
  std::string name;
  Inertial inertial;
  std::vector<Geometry> visuals;
  std::vector<Geometry> collisions;
};

enum class JointType { kRevolute, kPrismatic };

struct Joint {
  std::string name;
  JointType type = JointType::kRevolute;
  Isometry3d origin = Isometry3d::Identity();  // child frame in the parent frame at q = 0
  Vector3d axis{0, 0, 1};                      // unit, in the child frame
  bool limited = true;
  double lower = 0, upper = 0;  // [rad] or [m]
  double max_velocity = 1;      // [rad/s] or [m/s]
  double max_effort = 0;        // [N m] or [N]; 0 when the model does not say
};

class RobotModel {
 public:
  std::string name;
  std::vector<Link> links;    // links[0] is the root
  std::vector<Joint> joints;  // joints.size() == links.size() - 1
  // Tool centre point in the last link's frame; its z axis points out of the tool.
  Isometry3d tool = Isometry3d::Identity();

  int dof() const { return static_cast<int>(joints.size()); }
  int jointIndex(const std::string& joint_name) const;  // -1 when absent

  // World poses of every link frame (links.size() entries).
  std::vector<Isometry3d> linkPoses(const Isometry3d& base, const VectorXd& q) const;
  Isometry3d toolPose(const Isometry3d& base, const VectorXd& q) const;
  // Geometric Jacobian of the tool point: rows 0-2 linear velocity, 3-5 angular, world axes.
  Jacobian toolJacobian(const Isometry3d& base, const VectorXd& q) const;

  bool withinLimits(const VectorXd& q, double slack = 1e-9) const;
  VectorXd clampToLimits(const VectorXd& q) const;

  // Appends `child`: its root link is merged into this model's last link at `mount` (child root
  // frame in the last link's frame), its joints and links follow, and its tool becomes ours.
  void append(const RobotModel& child, const Isometry3d& mount);
  // Merges `link` (its frame at `pose` in the target's frame) into links[target].
  void mergeInto(std::size_t target, const Link& link, const Isometry3d& pose);
};

// Inertial of two bodies together, `b` given in a frame placed at `b_in_a` in a's frame.
Inertial combineInertials(const Inertial& a, const Inertial& b, const Isometry3d& b_in_a);

// Motion of one joint at position q (rotation about or translation along the axis).
Isometry3d jointMotion(const Joint& joint, double q);

}  // namespace rearrange::robots
