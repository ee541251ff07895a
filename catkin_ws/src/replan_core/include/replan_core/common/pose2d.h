/// @file
/// SE(2) poses on the floor, and the footstep type shared by the gait, environment and planner.
#pragma once

#include <Eigen/Geometry>
#include <cmath>

namespace replan {

/// Wraps an angle to (-pi, pi].
inline double wrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

/// A pose on the floor plane: position (m) and heading (rad).
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;

  Pose2D() = default;
  Pose2D(double x_in, double y_in, double yaw_in) : x(x_in), y(y_in), yaw(yaw_in) {}

  bool isFinite() const { return std::isfinite(x) && std::isfinite(y) && std::isfinite(yaw); }

  /// this ∘ other: `other` expressed in this pose's frame, returned in the world frame.
  Pose2D compose(const Pose2D& other) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {x + c * other.x - s * other.y, y + s * other.x + c * other.y, wrapAngle(yaw + other.yaw)};
  }
  /// The pose `other` expressed in this pose's frame.
  Pose2D relative(const Pose2D& other) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double dx = other.x - x, dy = other.y - y;
    return {c * dx + s * dy, -s * dx + c * dy, wrapAngle(other.yaw - yaw)};
  }
  Eigen::Vector2d position() const { return {x, y}; }
  /// The 3D pose of a frame lying on the floor at height z.
  Eigen::Isometry3d toIsometry(double z = 0.0) const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = Eigen::Vector3d(x, y, z);
    t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return t;
  }
};

enum class Side { kLeft = 0, kRight = 1 };

inline Side otherSide(Side s) { return s == Side::kLeft ? Side::kRight : Side::kLeft; }
inline const char* sideName(Side s) { return s == Side::kLeft ? "left" : "right"; }
/// +1 for left, -1 for right: the lateral sign of a foot relative to the feet centre.
inline double sideSign(Side s) { return s == Side::kLeft ? 1.0 : -1.0; }

/// One footstep of Ψᴺ: the foot that lands, where its sole centre lands, and the swing apex height.
struct Footstep {
  Side side = Side::kLeft;
  Pose2D pose;
  double apex_height = 0.05;
};

}  // namespace replan
