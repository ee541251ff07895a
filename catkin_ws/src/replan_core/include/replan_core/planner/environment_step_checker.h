/// @file
/// The production StepChecker: the environment module's precomputed swept volumes checked against the fused
/// OctoMap (one FCL query per volume in free space), plus foot placement.
#pragma once

#include <memory>

#include "replan_core/planner/action_set_step_checker.h"
#include "replan_core/swept_volume/swept_volume_checker.h"

namespace replan {

class EnvironmentStepChecker : public ActionSetStepChecker {
 public:
  EnvironmentStepChecker(std::shared_ptr<const SweptVolumeSet> volumes, std::shared_ptr<const OccupancyMap> map,
                         std::shared_ptr<const FloorZones> zones, const RobotConfig& robot,
                         const Eigen::AlignedBox2d& floor_bounds);

  StepValidity checkStep(const Footstep& support, int previous_action, int action) const override;
  /// The lift-off half-volume (SweptVolumeChecker::checkLiftOff).
  StepValidity checkLiftOff(const Footstep& support, int previous_action) const override;
  /// Placement and the landing half-volume only (SweptVolumeChecker::checkLanding).
  StepValidity checkStepAfterLiftOff(const Footstep& support, int previous_action, int action) const override;

  const SweptVolumeChecker& volumeChecker() const { return checker_; }
  /// The earliest colliding piece of a step (world frame), for markers and status; false if the step is free.
  bool collidingPiece(const Footstep& support, int previous_action, int action, PieceHit* hit) const;

 private:
  std::shared_ptr<const SweptVolumeSet> volumes_;
  SweptVolumeChecker checker_;
};

}  // namespace replan
