/// @file
/// Floor geometry of the soles: rectangles, support polygons (convex hulls), ZMP margins and foot overlap.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "replan_core/common/pose2d.h"

namespace replan {

/// The four corners of a sole rectangle (length along the foot x axis, width along y), counter-clockwise.
std::array<Eigen::Vector2d, 4> soleCorners(const Pose2D& foot, double length, double width);

/// Convex hull, counter-clockwise, of a point set (Andrew's monotone chain).
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points);

/// The support polygon of one sole, or of both soles in double support.
std::vector<Eigen::Vector2d> supportPolygon(const Pose2D& foot, double length, double width);
std::vector<Eigen::Vector2d> supportPolygon(const Pose2D& a, const Pose2D& b, double length, double width);

/// Signed distance from p to the boundary of a counter-clockwise convex polygon: positive inside. Outside, the
/// value is negative (the largest edge-line violation, a lower bound of the true distance). Real-time safe.
double polygonMargin(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

/// True when the two sole rectangles, each grown by `clearance` on every side, intersect (separating axes).
bool solesOverlap(const Pose2D& a, const Pose2D& b, double length, double width, double clearance);

}  // namespace replan
