#include "rearrange/robots/mesh.h"

#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <tuple>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace rearrange::robots {

Eigen::Vector3d TriangleMesh::lower() const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (const auto& v : vertices) lo = lo.cwiseMin(v);
  return lo;
}

Eigen::Vector3d TriangleMesh::upper() const {
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  for (const auto& v : vertices) hi = hi.cwiseMax(v);
  return hi;
}

TriangleMesh loadMesh(const std::string& path, const Eigen::Vector3d& scale) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals);
  if (scene == nullptr || scene->mNumMeshes == 0)
    throw std::runtime_error(path + ": cannot load mesh: " + importer.GetErrorString());
  TriangleMesh out;
  // node transforms are ignored: robot meshes (STL) have none
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const int offset = static_cast<int>(out.vertices.size());
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D& v = mesh->mVertices[i];
      out.vertices.emplace_back(v.x * scale.x(), v.y * scale.y(), v.z * scale.z());
      if (mesh->HasNormals()) {
        const aiVector3D& n = mesh->mNormals[i];
        Eigen::Vector3d normal(n.x / scale.x(), n.y / scale.y(), n.z / scale.z());
        out.normals.push_back(normal.norm() > 0 ? normal.normalized() : Eigen::Vector3d::UnitZ());
      }
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines after triangulation
      out.triangles.push_back({offset + static_cast<int>(face.mIndices[0]),
                               offset + static_cast<int>(face.mIndices[1]),
                               offset + static_cast<int>(face.mIndices[2])});
    }
  }
  if (out.normals.size() != out.vertices.size()) out.normals.clear();
  return out;
}

const TriangleMesh& cachedMesh(const std::string& path, const Eigen::Vector3d& scale) {
  static std::mutex mutex;
  static std::map<std::tuple<std::string, double, double, double>, std::unique_ptr<TriangleMesh>> cache;
  const auto key = std::make_tuple(path, scale.x(), scale.y(), scale.z());
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(key);
  if (it == cache.end())
    it = cache.emplace(key, std::make_unique<TriangleMesh>(loadMesh(path, scale))).first;
  return *it->second;
}

}  // namespace rearrange::robots
