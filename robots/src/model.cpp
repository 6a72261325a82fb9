#include "rearrange/robots/model.h"

#include <algorithm>
#include <stdexcept>

namespace rearrange::robots {

int RobotModel::jointIndex(const std::string& joint_name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == joint_name) return static_cast<int>(i);
  return -1;
}

Isometry3d jointMotion(const Joint& joint, double q) {
  Isometry3d m = Isometry3d::Identity();
  if (joint.type == JointType::kRevolute)
    m.linear() = Eigen::AngleAxisd(q, joint.axis).toRotationMatrix();
  else
    m.translation() = joint.axis * q;
  return m;
}

std::vector<Isometry3d> RobotModel::linkPoses(const Isometry3d& base, const VectorXd& q) const {
  if (q.size() != dof()) throw std::invalid_argument("linkPoses: q has the wrong size");
  std::vector<Isometry3d> poses(links.size());
  poses[0] = base;
  for (std::size_t i = 0; i < joints.size(); ++i)
    poses[i + 1] = poses[i] * joints[i].origin * jointMotion(joints[i], q[static_cast<Eigen::Index>(i)]);
  return poses;
}

Isometry3d RobotModel::toolPose(const Isometry3d& base, const VectorXd& q) const {
  return linkPoses(base, q).back() * tool;
}

Jacobian RobotModel::toolJacobian(const Isometry3d& base, const VectorXd& q) const {
  const std::vector<Isometry3d> poses = linkPoses(base, q);
  const Vector3d p = (poses.back() * tool).translation();
  Jacobian jac(6, dof());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    // the joint frame is the child link frame at its own q
    const Isometry3d& frame = poses[i + 1];
    const Vector3d axis = frame.linear() * joints[i].axis;
    const auto c = static_cast<Eigen::Index>(i);
    if (joints[i].type == JointType::kRevolute) {
      jac.block<3, 1>(0, c) = axis.cross(p - frame.translation());
      jac.block<3, 1>(3, c) = axis;
    } else {
      jac.block<3, 1>(0, c) = axis;
      jac.block<3, 1>(3, c).setZero();
    }
  }
  return jac;
}

bool RobotModel::withinLimits(const VectorXd& q, double slack) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    if (joints[i].limited && (q[c] < joints[i].lower - slack || q[c] > joints[i].upper + slack))
      return false;
  }
  return true;
}

VectorXd RobotModel::clampToLimits(const VectorXd& q) const {
  VectorXd out = q;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    if (joints[i].limited) out[c] = std::clamp(out[c], joints[i].lower, joints[i].upper);
  }
  return out;
}

Inertial combineInertials(const Inertial& a, const Inertial& b, const Isometry3d& b_in_a) {
  Inertial out;
  out.mass = a.mass + b.mass;
  if (out.mass <= 0) return out;
  const Vector3d b_com = b_in_a * b.com;
  out.com = (a.mass * a.com + b.mass * b_com) / out.mass;
  // parallel-axis theorem: I_about_c = I_com + m (|d|^2 E - d d^T)
  auto shifted = [&](const Eigen::Matrix3d& inertia, double m, const Vector3d& com) {
    const Vector3d d = com - out.com;
    return Eigen::Matrix3d(inertia + m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  const Eigen::Matrix3d rb = b_in_a.linear();
  out.inertia = shifted(a.inertia, a.mass, a.com) + shifted(rb * b.inertia * rb.transpose(), b.mass, b_com);
  return out;
}

void RobotModel::mergeInto(std::size_t target, const Link& link, const Isometry3d& pose) {
  Link& t = links.at(target);
  t.inertial = combineInertials(t.inertial, link.inertial, pose);
  for (Geometry g : link.visuals) {
    g.origin = pose * g.origin;
    t.visuals.push_back(g);
  }
  for (Geometry g : link.collisions) {
    g.origin = pose * g.origin;
    t.collisions.push_back(g);
  }
}

void RobotModel::append(const RobotModel& child, const Isometry3d& mount) {
  if (links.empty() || child.links.empty()) throw std::invalid_argument("append: empty model");
  const std::size_t last = links.size() - 1;
  mergeInto(last, child.links[0], mount);
  for (std::size_t i = 0; i < child.joints.size(); ++i) {
    Joint j = child.joints[i];
    if (i == 0) j.origin = mount * j.origin;
    joints.push_back(j);
    links.push_back(child.links[i + 1]);
  }
  tool = child.joints.empty() ? mount * child.tool : child.tool;
}

}  // namespace rearrange::robots
