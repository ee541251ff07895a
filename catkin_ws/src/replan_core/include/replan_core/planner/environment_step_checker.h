/// @file
/// The production StepChecker: the environment module's action set and swept volumes checked against the fused
/// OctoMap, plus foot placement (sole inside the floor bounds, outside every floor zone).
#pragma once

#include <memory>

#include "replan_core/environment/floor_zones.h"
#include "replan_core/environment/occupancy_map.h"
#include "replan_core/model/robot_config.h"
#include "replan_core/planner/step_checker.h"
#include "replan_core/swept_volume/swept_volume_checker.h"

namespace replan {

class EnvironmentStepChecker : public StepChecker {
 public:
  /// `map` and `zones` are read at every check (they may change between planning queries, never during one).
  EnvironmentStepChecker(std::shared_ptr<const SweptVolumeSet> volumes, std::shared_ptr<const OccupancyMap> map,
                         std::shared_ptr<const FloorZones> zones, const RobotConfig& robot,
                         const Eigen::AlignedBox2d& floor_bounds);

  int actionCount() const override { return static_cast<int>(volumes_->actions().size()); }
  Footstep landing(const Footstep& support, int action) const override;
  StepValidity checkStep(const Footstep& support, int previous_action, int action) const override;
  StepValidity checkStance(const Footstep& left, const Footstep& right) const override;
  int stanceAction(const Footstep& support, const Footstep& other) const override;
  Eigen::AlignedBox2d floorBounds() const override { return floor_; }
  double feetSeparation() const override { return separation_; }

  void setFloorBounds(const Eigen::AlignedBox2d& bounds) { floor_ = bounds; }
  const SweptVolumeChecker& volumeChecker() const { return checker_; }
  const ActionSet& actions() const { return volumes_->actions(); }
  /// Is the sole inside the floor bounds and outside every zone?
  StepValidity checkPlacement(const Footstep& foot) const;
  /// The earliest colliding piece of a step (world frame), for markers and status; false if the step is free.
  bool collidingPiece(const Footstep& support, int previous_action, int action, PieceHit* hit) const;

 private:
  std::shared_ptr<const SweptVolumeSet> volumes_;
  std::shared_ptr<const OccupancyMap> map_;
  std::shared_ptr<const FloorZones> zones_;
  SweptVolumeChecker checker_;
  double sole_length_;
  double sole_width_;
  double separation_;
  double leg_height_;  ///< standing legs: a box of the sole's footprint up to this height
  Eigen::AlignedBox2d floor_;
};

}  // namespace replan
