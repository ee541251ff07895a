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

/// True when a swing foot moving from `from` to `to` (straight, yaw along the shorter arc, as the gait moves it on the
/// floor plane) would pass through the `stance` sole: its sole at a quarter, half and three quarters of the way
/// overlaps the stance sole. The gait refuses such a step; the planner must not propose it.
bool swingCutsThroughStance(const Pose2D& stance, const Pose2D& from, const Pose2D& to, double length, double width);

}  // namespace replan
