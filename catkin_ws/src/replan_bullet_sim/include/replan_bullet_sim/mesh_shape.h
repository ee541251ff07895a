/// @file
/// Meshes for collision: loaded through assimp, turned into Bullet convex hulls (URDF links and scenario obstacles).
#pragma once

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace replan {
namespace sim {

enum class MeshStatus { kOk, kFileNotFound, kParseError, kEmpty, kNonFinite };
const char* toString(MeshStatus s);

/// Resolves "package://<pkg>/rest" (next to replan_description's source folder), "file://" and relative paths
/// (against `base_dir`) to a file path.
std::string resolveMeshPath(const std::string& uri, const std::string& base_dir);

/// All vertices of all meshes in the file, scaled component-wise. The error names the file.
MeshStatus loadMeshVertices(const std::string& path, const Eigen::Vector3d& scale,
                            std::vector<Eigen::Vector3d>* vertices, std::string* error);

/// The convex hull of `vertices`, reduced to its hull points, with a small collision margin.
std::unique_ptr<btConvexHullShape> makeConvexHull(const std::vector<Eigen::Vector3d>& vertices, double margin);

}  // namespace sim
}  // namespace replan
