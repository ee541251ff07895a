/// @file
/// Meshes for collision, loaded by replan_core (collision_mesh.h), as Bullet convex hulls (URDF links and scenario
/// obstacles).
#pragma once

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "replan_core/model/collision_mesh.h"

namespace replan {
namespace sim {

/// The convex hull of `vertices`, reduced to its hull points, with a small collision margin.
std::unique_ptr<btConvexHullShape> makeConvexHull(const std::vector<Eigen::Vector3d>& vertices, double margin);

}  // namespace sim
}  // namespace replan
