#include "rearrange/robots/urdf.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <urdf_parser/urdf_parser.h>

namespace rearrange::robots {
namespace {

namespace fs = std::filesystem;

Isometry3d toIsometry(const urdf::Pose& p) {
  Isometry3d t = Isometry3d::Identity();
  t.translation() = Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return t;
}

std::string resolveMesh(const std::string& file_name, const fs::path& urdf_dir) {
  std::string name = file_name;
  const std::string package = "package://", file = "file://";
  if (name.rfind(file, 0) == 0) return name.substr(file.size());
  if (name.rfind(package, 0) == 0) {
    // package://NAME/rest: without a ROS package index, NAME is taken to be the URDF's folder
    const std::string rest = name.substr(package.size());
    const auto slash = rest.find('/');
    name = slash == std::string::npos ? rest : rest.substr(slash + 1);
  }
  const fs::path p(name);
  return (p.is_absolute() ? p : urdf_dir / p).lexically_normal().string();
}

bool convertGeometry(const urdf::GeometrySharedPtr& g, const fs::path& urdf_dir, Geometry& out) {
  if (!g) return false;
  switch (g->type) {
    case urdf::Geometry::SPHERE:
      out.kind = GeometryKind::kSphere;
      out.radius = static_cast<const urdf::Sphere&>(*g).radius;
      return true;
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*g);
      out.kind = GeometryKind::kBox;
      out.box_size = Vector3d(b.dim.x, b.dim.y, b.dim.z);
      return true;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*g);
      out.kind = GeometryKind::kCylinder;
      out.radius = c.radius;
      out.length = c.length;
      return true;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*g);
      out.kind = GeometryKind::kMesh;
      out.mesh_path = resolveMesh(m.filename, urdf_dir);
      out.mesh_scale = Vector3d(m.scale.x, m.scale.y, m.scale.z);
      return true;
    }
  }
  return false;
}

Link convertLink(const urdf::ModelInterface& model, const urdf::Link& in, const fs::path& urdf_dir) {
  Link out;
  out.name = in.name;
  if (in.inertial) {
    const Isometry3d frame = toIsometry(in.inertial->origin);
    Eigen::Matrix3d inertia;
    const auto& i = *in.inertial;
    inertia << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
    out.inertial.mass = i.mass;
    out.inertial.com = frame.translation();
    out.inertial.inertia = frame.linear() * inertia * frame.linear().transpose();
  }
  for (const auto& v : in.visual_array) {
    Geometry g;
    if (!convertGeometry(v->geometry, urdf_dir, g)) continue;
    g.origin = toIsometry(v->origin);
    urdf::MaterialConstSharedPtr material = v->material;
    if (!material && !v->material_name.empty()) material = model.getMaterial(v->material_name);
    if (material) g.rgba = Eigen::Vector4d(material->color.r, material->color.g, material->color.b, material->color.a);
    out.visuals.push_back(g);
  }
  for (const auto& c : in.collision_array) {
    Geometry g;
    if (!convertGeometry(c->geometry, urdf_dir, g)) continue;
    g.origin = toIsometry(c->origin);
    out.collisions.push_back(g);
  }
  return out;
}

// Merges every fixed-joint descendant of `link` that is not on the chain into model.links[target].
void mergeFixedChildren(const urdf::ModelInterface& urdf_model, const urdf::Link& link,
                        const std::string& skip_child, const Isometry3d& pose, std::size_t target,
                        const fs::path& urdf_dir, RobotModel& model) {
  for (const auto& joint : link.child_joints) {
    if (joint->type != urdf::Joint::FIXED || joint->child_link_name == skip_child) continue;
    const auto child = urdf_model.getLink(joint->child_link_name);
    if (!child) continue;
    const Isometry3d child_pose = pose * toIsometry(joint->parent_to_joint_origin_transform);
    model.mergeInto(target, convertLink(urdf_model, *child, urdf_dir), child_pose);
    mergeFixedChildren(urdf_model, *child, "", child_pose, target, urdf_dir, model);
  }
}

}  // namespace

RobotModel loadUrdf(const std::string& path, const std::string& root_link, const std::string& tip_link) {
  const urdf::ModelInterfaceSharedPtr parsed = urdf::parseURDFFile(path);
  if (!parsed) throw std::runtime_error(path + ": cannot parse URDF");
  const fs::path urdf_dir = fs::absolute(fs::path(path)).parent_path();

  // the chain, tip first, then reversed
  std::vector<urdf::LinkConstSharedPtr> chain;
  urdf::LinkConstSharedPtr link = parsed->getLink(tip_link);
  if (!link) throw std::runtime_error(path + ": no link named '" + tip_link + "'");
  while (link && link->name != root_link) {
    chain.push_back(link);
    link = link->getParent();
  }
  if (!link) throw std::runtime_error(path + ": '" + root_link + "' is not an ancestor of '" + tip_link + "'");
  chain.push_back(link);
  std::reverse(chain.begin(), chain.end());

  RobotModel model;
  model.name = parsed->getName();
  model.links.push_back(convertLink(*parsed, *chain[0], urdf_dir));
  // pose of the current URDF link in the frame of the model link it is merged into
  Isometry3d merged_pose = Isometry3d::Identity();
  for (std::size_t k = 1; k < chain.size(); ++k) {
    const urdf::Joint& uj = *chain[k]->parent_joint;
    mergeFixedChildren(*parsed, *chain[k - 1], chain[k]->name, merged_pose, model.links.size() - 1,
                       urdf_dir, model);
    const Isometry3d origin = merged_pose * toIsometry(uj.parent_to_joint_origin_transform);
    if (uj.type == urdf::Joint::FIXED) {
      model.mergeInto(model.links.size() - 1, convertLink(*parsed, *chain[k], urdf_dir), origin);
      merged_pose = origin;
      continue;
    }
    Joint j;
    j.name = uj.name;
    j.origin = origin;
    j.axis = Vector3d(uj.axis.x, uj.axis.y, uj.axis.z).normalized();
    switch (uj.type) {
      case urdf::Joint::REVOLUTE: j.type = JointType::kRevolute; break;
      case urdf::Joint::CONTINUOUS: j.type = JointType::kRevolute; j.limited = false; break;
      case urdf::Joint::PRISMATIC: j.type = JointType::kPrismatic; break;
      default: throw std::runtime_error(path + ": joint '" + uj.name + "' has an unsupported type");
    }
    if (uj.limits) {
      j.lower = uj.limits->lower;
      j.upper = uj.limits->upper;
      j.max_velocity = uj.limits->velocity;
      j.max_effort = uj.limits->effort;
    } else if (j.limited) {
      throw std::runtime_error(path + ": joint '" + uj.name + "' has no <limit>");
    }
    model.joints.push_back(j);
    model.links.push_back(convertLink(*parsed, *chain[k], urdf_dir));
    merged_pose = Isometry3d::Identity();
  }
  mergeFixedChildren(*parsed, *chain.back(), "", merged_pose, model.links.size() - 1, urdf_dir, model);
  return model;
}

}  // namespace rearrange::robots
