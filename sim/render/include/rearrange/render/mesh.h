#pragma once
// Triangle meshes on the CPU for the GPU: primitives built here (cylinder, box, sphere, ring,
// arrow). Meshes from files come through robots/ (assimp), see robot_view.h.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace rearrange::render {

struct Mesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;  // one per position
  std::vector<unsigned> indices;         // triangles
};

// Closed cylinder along z, centred at the origin.
Mesh cylinderMesh(float radius, float height, int segments = 64);
// Axis-aligned box centred at the origin.
Mesh boxMesh(const Eigen::Vector3f& size);
// UV sphere centred at the origin.
Mesh sphereMesh(float radius, int segments = 32, int rings = 16);
// Flat annulus in the z = 0 plane, facing +z.
Mesh ringMesh(float inner_radius, float outer_radius, int segments = 64);
// Flat arrow in the z = 0 plane from (0, 0) to (length, 0), facing +z.
Mesh arrowMesh(float length, float shaft_width, float head_length, float head_width);

}  // namespace rearrange::render
