/// @file
/// Obstacles in motion, checked in space and time: a box the robot occupies over a time window is tested against
/// where each moving obstacle may be over that window, from its motion estimate (environment/obstacle_motion.h).
///
/// Over a window [t_begin, t_end] an obstacle's bounding box is taken at the window's middle and grown to hold it at
/// every instant of the window: by the way its centre travels, by the reach of its rotation (the box's radius times
/// the angle turned), by `sigmas` standard deviations of the predicted position and rotation at t_end, and by the
/// prediction's allowance for acceleration (ObstacleMotion::positionAllowance); an oscillating obstacle, taken at
/// the middle of its recent range, also by that range and its recent turns (ObstacleMotion::envelope_*). The test
/// against the robot's box is the separating-axis test of two oriented boxes. Conservative by construction: it may
/// report an overlap where none happens, never the reverse, as long as the obstacle moves within its uncertainty.
///
/// Frames: boxes in the map frame; times in seconds on the motion estimates' clock.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "replan_core/environment/obstacle_motion.h"

namespace replan {

struct MovingObstacle {
  std::string id;
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  ///< m, of the shape's bounding box, in its own frame
  ObstacleMotion motion;                                   ///< its pose at motion.stamp, velocities, uncertainty
};

class MovingObstacles {
 public:
  /// `sigmas`: standard deviations of the prediction's uncertainty added around each obstacle.
  explicit MovingObstacles(double sigmas = 3.0) : sigmas_(sigmas) {}
  void set(std::vector<MovingObstacle> obstacles) { obstacles_ = std::move(obstacles); }
  const std::vector<MovingObstacle>& obstacles() const { return obstacles_; }
  bool empty() const { return obstacles_.empty(); }
  double sigmas() const { return sigmas_; }

  /// True when the box (pose and half extents, map frame) may overlap some obstacle at some instant of [t_begin,
  /// t_end] (s; t_begin <= t_end). Real-time safe.
  bool boxMayTouch(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half, double t_begin, double t_end) const;

  /// The oriented box that holds obstacle `o` over [t_begin, t_end] (see the file comment). Real-time safe.
  void sweptBox(const MovingObstacle& o, double t_begin, double t_end, Eigen::Isometry3d* pose,
                Eigen::Vector3d* half) const;

 private:
  std::vector<MovingObstacle> obstacles_;
  double sigmas_;
};

/// Separating-axis test of two oriented boxes (poses and half extents in one frame): true when they overlap or
/// touch. Real-time safe.
bool boxesOverlap(const Eigen::Isometry3d& a, const Eigen::Vector3d& ha, const Eigen::Isometry3d& b,
                  const Eigen::Vector3d& hb);

}  // namespace replan
