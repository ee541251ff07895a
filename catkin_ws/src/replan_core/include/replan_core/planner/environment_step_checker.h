/// @file
/// The production StepChecker: the environment module's precomputed swept volumes checked against the fused
/// OctoMap (one FCL query per volume in free space), plus foot placement, plus the obstacles in motion
/// (environment/moving_obstacles.h) in space and time: the map holds the still obstacles only.
#pragma once

#include <cmath>
#include <memory>

#include "replan_core/environment/moving_obstacles.h"
#include "replan_core/planner/action_set_step_checker.h"
#include "replan_core/swept_volume/swept_volume_checker.h"

namespace replan {

class EnvironmentStepChecker : public ActionSetStepChecker {
 public:
  EnvironmentStepChecker(std::shared_ptr<const SweptVolumeSet> volumes, std::shared_ptr<const OccupancyMap> map,
                         std::shared_ptr<const FloorZones> zones, const RobotConfig& robot,
                         const Eigen::AlignedBox2d& floor_bounds);

  StepValidity checkStep(const Footstep& support, int previous_action, int action) const override;
  /// The map's check, then each piece of the step against the moving obstacles over the instants it is swept.
  StepValidity checkStepAt(const Footstep& support, int previous_action, int action, double lift_off) const override;
  /// The obstacles in motion, besides the map. A step whose time is not known (checkStep) meets them anywhere over
  /// [from, to] (s, their estimates' clock): what the planner's new steps are checked against; checkStepAt over its
  /// own instants. Null: none.
  void setMovingObstacles(std::shared_ptr<const MovingObstacles> moving, double from, double to);
  const MovingObstacles* movingObstacles() const { return moving_.get(); }
  /// The lift-off half-volume (SweptVolumeChecker::checkLiftOff).
  StepValidity checkLiftOff(const Footstep& support, int previous_action) const override;
  /// Placement and the landing half-volume only (SweptVolumeChecker::checkLanding).
  StepValidity checkStepAfterLiftOff(const Footstep& support, int previous_action, int action) const override;

  const SweptVolumeChecker& volumeChecker() const { return checker_; }
  /// The earliest colliding piece of a step (world frame), for markers and status; false if the step is free.
  bool collidingPiece(const Footstep& support, int previous_action, int action, PieceHit* hit) const;

 private:
  /// The step's pieces against the moving obstacles: each over its own window after `lift_off`, or over the whole
  /// [from, to] when `lift_off` is NaN. Allocates nothing: it runs for every step the search takes near one. On a
  /// meeting, `after` (when given) is set to the begin of the piece found (s after lift-off).
  bool meetsMovingObstacle(const Footstep& support, int previous_action, int action, double lift_off,
                           double* after = nullptr) const;
  StepValidity withMoving(StepValidity v, const Footstep& support, int previous_action, int action,
                          double lift_off) const;

  std::shared_ptr<const SweptVolumeSet> volumes_;
  SweptVolumeChecker checker_;
  std::shared_ptr<const MovingObstacles> moving_;
  double moving_from_ = 0.0, moving_to_ = 0.0;
  double reach_ = 0.0;      ///< m, farthest piece corner of any volume from its support sole, horizontally
  double step_time_ = 0.0;  ///< s, latest piece end of any volume after its lift-off
};

}  // namespace replan
