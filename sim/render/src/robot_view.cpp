#include "rearrange/render/robot_view.h"

#include <algorithm>
#include <cmath>

#include "rearrange/robots/mesh.h"

namespace rearrange::render {
namespace {

Mesh fromRobotMesh(const robots::TriangleMesh& t) {
  Mesh m;
  // flat shading needs per-face normals where the file has none
  const bool has_normals = t.normals.size() == t.vertices.size();
  if (has_normals) {
    for (std::size_t i = 0; i < t.vertices.size(); ++i) {
      m.positions.push_back(t.vertices[i].cast<float>());
      m.normals.push_back(t.normals[i].cast<float>());
    }
    for (const auto& tri : t.triangles)
      for (int k : tri) m.indices.push_back(static_cast<unsigned>(k));
  } else {
    for (const auto& tri : t.triangles) {
      const Eigen::Vector3d n = (t.vertices[tri[1]] - t.vertices[tri[0]]).cross(t.vertices[tri[2]] - t.vertices[tri[0]]);
      const Eigen::Vector3f nf = (n.norm() > 0 ? n.normalized() : Eigen::Vector3d(0, 0, 1)).cast<float>();
      for (int k : tri) {
        m.indices.push_back(static_cast<unsigned>(m.positions.size()));
        m.positions.push_back(t.vertices[k].cast<float>());
        m.normals.push_back(nf);
      }
    }
  }
  return m;
}

// Model colours, lifted off pure black: a black link under Phong lighting would be a silhouette.
Rgb toRgb(const Eigen::Vector4d& c) {
  const auto q = [](double v) { return static_cast<std::uint8_t>(std::lround(255 * std::clamp(0.18 + 0.82 * v, 0.0, 1.0))); };
  return {q(c[0]), q(c[1]), q(c[2])};
}

}  // namespace

RobotDrawer::RobotDrawer(Renderer& renderer, const robots::RobotModel& model) {
  MeshId box = -1, cylinder = -1, sphere = -1;
  for (std::size_t l = 0; l < model.links.size(); ++l)
    for (const robots::Geometry& g : model.links[l].visuals) {
      Part p{l, -1, g.origin, Eigen::Vector3d::Ones(), toRgb(g.rgba)};
      switch (g.kind) {
        case robots::GeometryKind::kMesh:
          p.mesh = renderer.upload(fromRobotMesh(robots::cachedMesh(g.mesh_path, g.mesh_scale)));
          break;
        case robots::GeometryKind::kBox:
          if (box < 0) box = renderer.upload(boxMesh(Eigen::Vector3f(1, 1, 1)));
          p.mesh = box;
          p.scale = g.box_size;
          break;
        case robots::GeometryKind::kCylinder:
          if (cylinder < 0) cylinder = renderer.upload(cylinderMesh(1.0f, 1.0f, 48));
          p.mesh = cylinder;
          p.scale = Eigen::Vector3d(g.radius, g.radius, g.length);
          break;
        case robots::GeometryKind::kSphere:
          if (sphere < 0) sphere = renderer.upload(sphereMesh(1.0f));
          p.mesh = sphere;
          p.scale = Eigen::Vector3d::Constant(g.radius);
          break;
      }
      parts_.push_back(p);
    }
}

std::vector<DrawItem> RobotDrawer::items(const std::vector<Eigen::Isometry3d>& link_poses) const {
  std::vector<DrawItem> out;
  out.reserve(parts_.size());
  for (const Part& p : parts_) {
    if (p.link >= link_poses.size()) continue;
    Eigen::Affine3d t(link_poses[p.link] * p.origin);
    t.scale(p.scale);
    out.push_back({p.mesh, t.matrix().cast<float>(), p.colour, false});
  }
  return out;
}

}  // namespace rearrange::render
