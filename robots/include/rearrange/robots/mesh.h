#pragma once
// Triangle meshes of robot links, loaded with assimp (STL, OBJ, DAE, glTF). Used for collision
// hulls in physics and for drawing.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace rearrange::robots {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;         // in the mesh file's frame, scaled
  std::vector<std::array<int, 3>> triangles;     // indices into vertices
  std::vector<Eigen::Vector3d> normals;          // per vertex, unit (empty when the file has none)

  Eigen::Vector3d lower() const;  // axis-aligned bounds
  Eigen::Vector3d upper() const;
};

// All meshes of the file joined into one, scaled per axis. Identical vertices are merged.
// Throws std::runtime_error("PATH: cannot load mesh: REASON").
TriangleMesh loadMesh(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

// Same, cached by (path, scale) for the process: meshes are read once however many worlds
// are built. Thread-safe.
const TriangleMesh& cachedMesh(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

}  // namespace rearrange::robots
