/// @file
/// The swing foot between lift-off and touch-down. The sole stays flat (no roll or pitch).
///
/// x, y and yaw follow a quintic phase s(t) from the start to the landing pose over [kLiftFraction, 1 −
/// kLiftFraction] of the swing, so the foot leaves and reaches the floor vertically. The height is the sum of
/// a lift to the clearance height (kClearance, or half the apex if lower), quintic over the first and last
/// 2·kLiftFraction of the swing, and a bump over the phase, (apex − clearance)·16 s²(1 − s)². The bump is
/// highest halfway between the two poses, where an obstacle between them is, and low while the foot is still
/// behind the body: that keeps a 0.25 m apex within the ankle's range. Position, velocity and acceleration are
/// continuous and zero at both ends.
///
/// Stepping over an obstacle (SwingShape::kLiftTraverseLower) the foot instead rises vertically to most of the
/// apex before it moves forward, traverses at the apex height and descends vertically: the height is a quintic
/// rise over the first kRiseFraction of the swing, held, and a quintic descent over the last kRiseFraction; the
/// horizontal phase runs over [kTraverseFraction, 1 − kTraverseFraction]. Continuous up to the acceleration.
/// Such a swing can also pitch its sole toe-down about the toe edge (the toe keeps the path above, the heel rises):
/// the pitch rises with the height over the first kRiseFraction, holds, and returns to flat over
/// [kRiseFraction, 1 − kTraverseFraction] (quintic, C2), so that the sole is flat for the last part of the descent
/// and at touch-down.
#pragma once

#include <Eigen/Geometry>

#include "replan_core/common/pose2d.h"

namespace replan {

/// Height profile of a swing.
enum class SwingShape {
  kBump,               ///< low lift, then a bump over the horizontal phase, highest halfway (normal steps)
  kLiftTraverseLower,  ///< vertical rise to the apex, horizontal traverse at height, vertical descent (obstacles)
};

class SwingTrajectory {
 public:
  /// Fraction of the swing before the horizontal motion starts (and after it ends): the foot moves vertically.
  static constexpr double kLiftFraction = 0.15;
  /// m; height of the lift part (capped at half the apex); the foot is at half of it when it starts moving.
  static constexpr double kClearance = 0.02;

  /// kLiftTraverseLower: fraction of the swing before the horizontal motion starts (and after it ends).
  static constexpr double kTraverseFraction = 0.20;
  /// kLiftTraverseLower: fraction of the swing over which the foot rises to the apex (and descends from it).
  static constexpr double kRiseFraction = 0.35;

  SwingTrajectory() = default;
  /// `toe_pitch` (rad, toe down; kLiftTraverseLower only) about the toe edge, `toe_offset` (m) ahead of the sole
  /// centre.
  SwingTrajectory(const Pose2D& start, const Pose2D& end, double apex_height, double duration,
                  SwingShape shape = SwingShape::kBump, double toe_pitch = 0.0, double toe_offset = 0.0);

  SwingShape shape() const { return shape_; }
  double toePitch() const { return toe_pitch_; }
  /// Sole pitch (rad, toe down) at time t. Real-time safe.
  double pitch(double t, double* rate = nullptr) const;

  double duration() const { return duration_; }
  double apexHeight() const { return apex_; }
  double clearance() const { return clearance_; }
  const Pose2D& start() const { return start_; }
  const Pose2D& end() const { return end_; }

  /// Sole pose at time t in [0, duration] (clamped). Real-time safe.
  Eigen::Isometry3d pose(double t) const;
  /// Linear velocity of the sole centre and yaw rate at time t. Real-time safe.
  Eigen::Vector3d velocity(double t, double* yaw_rate = nullptr) const;

 private:
  double horizontalPhase(double t, double* rate) const;
  double height(double t, double* rate) const;

  Pose2D start_, end_;
  double delta_yaw_ = 0.0;
  double apex_ = 0.0;
  double clearance_ = 0.0;
  double duration_ = 1.0;
  SwingShape shape_ = SwingShape::kBump;
  double toe_pitch_ = 0.0, toe_offset_ = 0.0;
};

}  // namespace replan
