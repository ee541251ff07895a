/// @file
/// The 3D convex hull of a point set (qhull): the collision shape of a mesh link. A hull holds every point of the
/// mesh, so a check against it never misses a contact of the mesh.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

namespace replan {

struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;      ///< the hull's extreme points, a subset of the input
  std::vector<std::array<int, 3>> triangles;  ///< indices into vertices, counter-clockwise seen from outside
};

/// Hull of `points` (>= 4, not coplanar). Returns false with qhull's reason otherwise.
bool convexHull(const std::vector<Eigen::Vector3d>& points, ConvexHull* hull, std::string* error);

/// A tight oriented box around `points`: the smallest by volume of the boxes aligned with the input frame, with the
/// points' principal axes, and with each hull face (its normal and the principal axes of the points in its plane).
/// Its centre and axes are `frame` (in the points' frame), its half extents `half`; it holds every point.
void tightBox(const std::vector<Eigen::Vector3d>& points, const ConvexHull& hull, Eigen::Isometry3d* frame,
              Eigen::Vector3d* half);

}  // namespace replan
