#include "replan_core/model/collision_mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <sys/stat.h>

#include <assimp/Importer.hpp>
#include <cstdlib>
#include <sstream>

#include "replan_core/model/robot_config.h"

namespace replan {
namespace {

bool isFile(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string parentOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return "";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string baseName(const std::string& path) {
  std::string p = path;
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  const size_t slash = p.find_last_of('/');
  return slash == std::string::npos ? p : p.substr(slash + 1);
}

bool tryPath(const std::string& candidate, std::vector<std::string>* tried, std::string* path) {
  tried->push_back(candidate);
  if (!isFile(candidate)) return false;
  *path = candidate;
  return true;
}

// Vertices of the meshes under `node`, through the node transforms accumulated in `to_file`.
void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& to_file, const Eigen::Vector3d& scale,
             std::vector<Eigen::Vector3d>* vertices) {
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[i]];
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = to_file * mesh.mVertices[v];
      vertices->emplace_back(p.x * scale.x(), p.y * scale.y(), p.z * scale.z());
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    collect(scene, *node.mChildren[c], to_file * node.mChildren[c]->mTransformation, scale, vertices);
}

}  // namespace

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

std::vector<std::string> packageSearchPath() {
  std::vector<std::string> dirs;
  const char* env = std::getenv("ROS_PACKAGE_PATH");
  if (env) {
    std::stringstream ss(env);
    std::string dir;
    while (std::getline(ss, dir, ':'))
      if (!dir.empty()) dirs.push_back(dir);
  }
  const std::string description = descriptionDirectory();
  if (!description.empty()) {
    dirs.push_back(parentOf(description));
    dirs.push_back(description + "/third_party");
  }
  return dirs;
}

bool resolveMeshUri(const std::string& uri, const std::string& urdf_dir, const std::vector<std::string>& search_path,
                    std::string* path, std::string* error) {
  const std::string package_prefix = "package://", file_prefix = "file://";
  std::vector<std::string> tried;
  if (uri.compare(0, package_prefix.size(), package_prefix) == 0) {
    const std::string rest = uri.substr(package_prefix.size());
    const size_t slash = rest.find('/');
    const std::string package = rest.substr(0, slash);
    const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
    for (const std::string& dir : search_path) {
      if (tryPath(dir + "/" + rest, &tried, path)) return true;
      if (baseName(dir) == package && tryPath(dir + "/" + inside, &tried, path)) return true;
    }
    for (std::string dir = urdf_dir; !dir.empty() && dir != "/"; dir = parentOf(dir))
      if (baseName(dir) == package) {
        if (tryPath(dir + "/" + inside, &tried, path)) return true;
        break;
      }
  } else if (uri.compare(0, file_prefix.size(), file_prefix) == 0) {
    if (tryPath(uri.substr(file_prefix.size()), &tried, path)) return true;
  } else if (!uri.empty() && uri[0] == '/') {
    if (tryPath(uri, &tried, path)) return true;
  } else if (tryPath(urdf_dir.empty() ? uri : urdf_dir + "/" + uri, &tried, path)) {
    return true;
  }
  if (error) {
    *error = "mesh '" + uri + "' not found (tried:";
    for (const auto& t : tried) *error += " " + t;
    *error += tried.empty() ? " no package folder)" : ")";
  }
  return false;
}

MeshStatus loadMeshVertices(const std::string& path, const Eigen::Vector3d& scale,
                            std::vector<Eigen::Vector3d>* vertices, std::string* error) {
  vertices->clear();
  if (!isFile(path)) {
    if (error) *error = path + ": mesh file not found";
    return MeshStatus::kFileNotFound;
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (!scene || !scene->mRootNode) {
    if (error) *error = path + ": " + importer.GetErrorString();
    return MeshStatus::kParseError;
  }
  collect(*scene, *scene->mRootNode, aiMatrix4x4(), scale, vertices);
  for (const auto& x : *vertices) {
    if (!x.allFinite()) {
      if (error) *error = path + ": non-finite vertex";
      vertices->clear();
      return MeshStatus::kNonFinite;
    }
  }
  if (vertices->size() < 4) {
    if (error) *error = path + ": fewer than 4 vertices, no volume";
    return MeshStatus::kEmpty;
  }
  return MeshStatus::kOk;
}

}  // namespace replan
