/// @file
/// Collision meshes of URDF links: where their files are and what points they hold. ROS-free: `package://` URIs
/// resolve through a package search path the caller gives (ROS_PACKAGE_PATH's folders), not through rospack.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace replan {

enum class MeshStatus { kOk, kFileNotFound, kParseError, kEmpty, kNonFinite };
const char* toString(MeshStatus s);

/// The folders `package://` URIs are looked up in: $ROS_PACKAGE_PATH (colon-separated), then the folder holding
/// replan_description (this workspace's packages) and its third_party/ folder (robot models setup installs).
std::vector<std::string> packageSearchPath();

/// Resolves a mesh URI of a URDF to an existing file. "package://<pkg>/<rest>": <dir>/<pkg>/<rest> or, for a search
/// folder named <pkg>, <dir>/<rest>, for each folder of `search_path` in order, then <ancestor>/<rest> for the nearest
/// ancestor folder of the URDF named <pkg>. "file://<path>", absolute paths, and relative paths (against `urdf_dir`).
/// Returns false with the places tried in `error` when no file exists.
bool resolveMeshUri(const std::string& uri, const std::string& urdf_dir, const std::vector<std::string>& search_path,
                    std::string* path, std::string* error);

/// All vertices of all meshes in the file (assimp), in the file's frame, scaled component-wise. Node transforms below
/// the root apply; the root node's does not (assimp's conversion of Z-up files to Y-up: URDF meshes are Z-up, as
/// ROS's loaders read them). The error names the file.
MeshStatus loadMeshVertices(const std::string& path, const Eigen::Vector3d& scale,
                            std::vector<Eigen::Vector3d>* vertices, std::string* error);

}  // namespace replan
