#pragma once
// Triangle meshes on the CPU: primitives built here (cylinder, box, ring, arrow) and meshes
// loaded from files with assimp (STL, OBJ, DAE, glTF).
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
// All meshes of a file merged, with vertex positions scaled; throws InputError when the file
// cannot be loaded.
Mesh loadMesh(const std::string& path, float scale = 1.0f);

}  // namespace rearrange::render
