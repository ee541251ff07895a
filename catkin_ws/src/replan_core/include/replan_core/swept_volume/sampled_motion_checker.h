/// @file
/// Collision check of the robot's real link geometry at sampled instants of a φ_lower trajectory: the exact
/// reference at 1 ms, and the baseline of the original HRP-2 planner at 15 ms.
#pragma once

#include <fcl/geometry/octree/octree.h>

#include <memory>
#include <string>

#include "replan_core/swept_volume/robot_bodies.h"

namespace replan {

/// The time span of the i-th step taken in a trajectory that a swept-volume check of that step covers: from
/// its lift-off to the next lift-off (or, for the last step, to touch-down plus one double support). Seconds
/// since samples[0].
void stepSpan(const LowerBodyTrajectory& traj, size_t step, double double_support, double* t_begin, double* t_end);

class SampledMotionChecker {
 public:
  SampledMotionChecker(std::shared_ptr<const RobotBodies> bodies, std::shared_ptr<const fcl::OcTree<double>> tree);

  /// True when some body collides at some instant t0, t0 + period, ..., up to and including t1. With
  /// `prefilter`, bodies whose box over the whole span is free are skipped (same answer, fewer queries); the
  /// baseline runs without it. Sets the first colliding instant and body.
  bool collides(const LowerBodyTrajectory& traj, double t0, double t1, double period, bool prefilter,
                double* t_hit = nullptr, std::string* body = nullptr) const;

 private:
  std::shared_ptr<const RobotBodies> bodies_;
  std::shared_ptr<const fcl::OcTree<double>> tree_;
};

}  // namespace replan
