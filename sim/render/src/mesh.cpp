#include "rearrange/render/mesh.h"

#include <cmath>

namespace rearrange::render {
namespace {

constexpr float kTwoPi = 6.28318530717958647692f;

void addQuadFan(Mesh& m, unsigned a, unsigned b, unsigned c, unsigned d) {
  m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
}

unsigned addVertex(Mesh& m, const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
  m.positions.push_back(p);
  m.normals.push_back(n);
  return static_cast<unsigned>(m.positions.size() - 1);
}

}  // namespace

Mesh cylinderMesh(float r, float h, int segments) {
  Mesh m;
  const float z0 = -h / 2, z1 = h / 2;
  // side
  for (int i = 0; i <= segments; ++i) {
    const float a = kTwoPi * i / segments;
    const Eigen::Vector3f n(std::cos(a), std::sin(a), 0);
    addVertex(m, {r * n.x(), r * n.y(), z0}, n);
    addVertex(m, {r * n.x(), r * n.y(), z1}, n);
  }
  for (int i = 0; i < segments; ++i) {
    const unsigned b = 2 * i;
    addQuadFan(m, b, b + 2, b + 3, b + 1);
  }
  // caps
  for (const float z : {z0, z1}) {
    const Eigen::Vector3f n(0, 0, z > 0 ? 1.0f : -1.0f);
    const unsigned c = addVertex(m, {0, 0, z}, n);
    for (int i = 0; i <= segments; ++i) {
      const float a = kTwoPi * i / segments;
      addVertex(m, {r * std::cos(a), r * std::sin(a), z}, n);
    }
    for (int i = 0; i < segments; ++i) {
      if (z > 0) m.indices.insert(m.indices.end(), {c, c + 1 + i, c + 2 + i});
      else m.indices.insert(m.indices.end(), {c, c + 2 + i, c + 1 + i});
    }
  }
  return m;
}

Mesh boxMesh(const Eigen::Vector3f& size) {
  Mesh m;
  const Eigen::Vector3f h = size / 2;
  for (int axis = 0; axis < 3; ++axis)
    for (const float sign : {-1.0f, 1.0f}) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = sign;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      unsigned idx[4];
      const float us[4] = {-1, 1, 1, -1}, vs[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector3f p;
        p[axis] = sign * h[axis];
        p[u] = us[k] * h[u];
        p[v] = vs[k] * h[v];
        idx[k] = addVertex(m, p, n);
      }
      if (sign > 0) addQuadFan(m, idx[0], idx[1], idx[2], idx[3]);
      else addQuadFan(m, idx[0], idx[3], idx[2], idx[1]);
    }
  return m;
}

Mesh sphereMesh(float radius, int segments, int rings) {
  Mesh m;
  for (int r = 0; r <= rings; ++r) {
    const float phi = 3.14159265f * r / rings;
    for (int s = 0; s <= segments; ++s) {
      const float theta = kTwoPi * s / segments;
      const Eigen::Vector3f n(std::sin(phi) * std::cos(theta), std::sin(phi) * std::sin(theta), std::cos(phi));
      addVertex(m, radius * n, n);
    }
  }
  const unsigned row = static_cast<unsigned>(segments + 1);
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const unsigned a = r * row + s;
      addQuadFan(m, a, a + row, a + row + 1, a + 1);
    }
  return m;
}

Mesh ringMesh(float inner, float outer, int segments) {
  Mesh m;
  const Eigen::Vector3f n(0, 0, 1);
  for (int i = 0; i <= segments; ++i) {
    const float a = kTwoPi * i / segments;
    addVertex(m, {inner * std::cos(a), inner * std::sin(a), 0}, n);
    addVertex(m, {outer * std::cos(a), outer * std::sin(a), 0}, n);
  }
  for (int i = 0; i < segments; ++i) {
    const unsigned b = 2 * i;
    addQuadFan(m, b, b + 1, b + 3, b + 2);
  }
  return m;
}

Mesh arrowMesh(float length, float shaft_width, float head_length, float head_width) {
  Mesh m;
  const Eigen::Vector3f n(0, 0, 1);
  const float shaft_end = std::max(0.0f, length - head_length);
  const unsigned a = addVertex(m, {0, -shaft_width / 2, 0}, n);
  const unsigned b = addVertex(m, {shaft_end, -shaft_width / 2, 0}, n);
  const unsigned c = addVertex(m, {shaft_end, shaft_width / 2, 0}, n);
  const unsigned d = addVertex(m, {0, shaft_width / 2, 0}, n);
  addQuadFan(m, a, b, c, d);
  const unsigned e = addVertex(m, {shaft_end, -head_width / 2, 0}, n);
  const unsigned f = addVertex(m, {length, 0, 0}, n);
  const unsigned g = addVertex(m, {shaft_end, head_width / 2, 0}, n);
  m.indices.insert(m.indices.end(), {e, f, g});
  return m;
}

}  // namespace rearrange::render
