#include "replan_bullet_sim/mesh_shape.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <fstream>

#include "replan_core/model/robot_config.h"

namespace replan {
namespace sim {

const char* toString(MeshStatus s) {
  switch (s) {
    case MeshStatus::kOk:
      return "ok";
    case MeshStatus::kFileNotFound:
      return "mesh file not found";
    case MeshStatus::kParseError:
      return "mesh parse error";
    case MeshStatus::kEmpty:
      return "mesh has no vertices";
    case MeshStatus::kNonFinite:
      return "mesh has non-finite vertices";
  }
  return "?";
}

std::string resolveMeshPath(const std::string& uri, const std::string& base_dir) {
  const std::string package_prefix = "package://";
  const std::string file_prefix = "file://";
  if (uri.compare(0, package_prefix.size(), package_prefix) == 0) {
    // Packages of this workspace live next to replan_description; no rospack in the ROS-free library.
    const std::string rest = uri.substr(package_prefix.size());
    std::string src = descriptionDirectory();
    const size_t slash = src.find_last_of('/');
    src = slash == std::string::npos ? std::string(".") : src.substr(0, slash);
    return src + "/" + rest;
  }
  if (uri.compare(0, file_prefix.size(), file_prefix) == 0) return uri.substr(file_prefix.size());
  if (!uri.empty() && uri[0] == '/') return uri;
  return base_dir.empty() ? uri : base_dir + "/" + uri;
}

MeshStatus loadMeshVertices(const std::string& path, const Eigen::Vector3d& scale,
                            std::vector<Eigen::Vector3d>* vertices, std::string* error) {
  vertices->clear();
  if (!std::ifstream(path).good()) {
    if (error) *error = path + ": mesh file not found";
    return MeshStatus::kFileNotFound;
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (!scene || !scene->mRootNode) {
    if (error) *error = path + ": " + importer.GetErrorString();
    return MeshStatus::kParseError;
  }
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      const Eigen::Vector3d x(p.x * scale.x(), p.y * scale.y(), p.z * scale.z());
      if (!x.allFinite()) {
        if (error) *error = path + ": non-finite vertex";
        return MeshStatus::kNonFinite;
      }
      vertices->push_back(x);
    }
  }
  if (vertices->size() < 4) {
    if (error) *error = path + ": fewer than 4 vertices, no volume";
    return MeshStatus::kEmpty;
  }
  return MeshStatus::kOk;
}

std::unique_ptr<btConvexHullShape> makeConvexHull(const std::vector<Eigen::Vector3d>& vertices, double margin) {
  auto hull = std::make_unique<btConvexHullShape>();
  for (const auto& v : vertices) hull->addPoint(btVector3(v.x(), v.y(), v.z()), false);
  hull->recalcLocalAabb();
  hull->optimizeConvexHull();
  hull->setMargin(margin);
  return hull;
}

}  // namespace sim
}  // namespace replan
