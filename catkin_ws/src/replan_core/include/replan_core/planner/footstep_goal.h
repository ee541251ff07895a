/// @file
/// The goal of the footstep planner: the stance centre within the goal tolerance (position and heading).
#pragma once

#include <ompl/base/goals/GoalSampleableRegion.h>

#include "replan_core/common/pose2d.h"

namespace replan {

class FootstepGoal : public ompl::base::GoalSampleableRegion {
 public:
  FootstepGoal(const ompl::base::SpaceInformationPtr& si, const Pose2D& goal, double tolerance_xy, double tolerance_yaw,
               double separation);

  const Pose2D& goal() const { return goal_; }
  double toleranceXy() const { return tolerance_xy_; }
  double toleranceYaw() const { return tolerance_yaw_; }
  /// How far a feet centre is from the goal, as a fraction of the tolerances (position and heading summed):
  /// below 1 in both terms means accepted.
  double error(const Pose2D& centre) const;
  /// Is a feet centre within tolerance of the goal?
  bool accepts(const Pose2D& centre) const;

  /// Position distance of the state's stance centre to the goal, or +inf if its heading is out of tolerance.
  double distanceGoal(const ompl::base::State* st) const override;
  bool isSatisfied(const ompl::base::State* st, double* distance) const override;
  /// The goal stance's support foot, alternating left and right.
  void sampleGoal(ompl::base::State* st) const override;
  unsigned int maxSampleCount() const override { return 2; }

 private:
  Pose2D goal_;
  double tolerance_xy_;
  double tolerance_yaw_;
  double separation_;
  mutable unsigned int next_side_ = 0;
};

}  // namespace replan
