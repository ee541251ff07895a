/// @file
/// What every StepChecker over the environment's ActionSet shares: landings, the stance action, foot placement
/// (sole inside the floor bounds and outside the floor zones) and the standing-leg check. Subclasses decide how a
/// step's motion is checked: swept volumes (production), or the baselines' cruder models.
#pragma once

#include <memory>

#include "replan_core/action_set/action_set.h"
#include "replan_core/crossing/crossing_rules.h"
#include "replan_core/environment/floor_zones.h"
#include "replan_core/environment/occupancy_map.h"
#include "replan_core/model/robot_config.h"
#include "replan_core/planner/step_checker.h"

namespace replan {

class ActionSetStepChecker : public StepChecker {
 public:
  /// `map` and `zones` are read at every check (they may change between planning queries, never during one).
  ActionSetStepChecker(std::shared_ptr<const ActionSet> actions, std::shared_ptr<const OccupancyMap> map,
                       std::shared_ptr<const FloorZones> zones, const RobotConfig& robot,
                       const Eigen::AlignedBox2d& floor_bounds);

  int actionCount() const override { return static_cast<int>(actions_->size()); }
  Footstep landing(const Footstep& support, int action) const override;
  /// Placement of both soles, and the standing legs (a box over each sole up to the waist) against the map.
  StepValidity checkStance(const Footstep& left, const Footstep& right) const override;
  int stanceAction(const Footstep& support, const Footstep& other) const override;
  /// The action set's (a prep or lead action owns its lift-off: its swept volume holds its whole swing).
  const CrossingRules* crossingRules() const override { return &crossing_rules_; }
  Eigen::AlignedBox2d floorBounds() const override { return floor_; }
  /// The map's columns up to the body's top (kBodyTopPerWaist times the standing waist height) and the zones.
  bool fieldRaster(FieldRaster* raster) const override;
  double feetSeparation() const override { return separation_; }

  void setFloorBounds(const Eigen::AlignedBox2d& bounds) { floor_ = bounds; }
  const ActionSet& actions() const { return *actions_; }
  const OccupancyMap& map() const { return *map_; }
  /// Is the sole inside the floor bounds and outside every zone?
  StepValidity checkPlacement(const Footstep& foot) const;
  /// Checks the common preconditions of a step (finite support, known actions, landing placement).
  StepValidity checkStepPreconditions(const Footstep& support, int previous_action, int action) const;

 protected:
  /// Does an oriented box (world frame) touch an occupied cell?
  bool boxCollides(const Eigen::Isometry3d& pose, const Eigen::Vector3d& size) const;

  std::shared_ptr<const ActionSet> actions_;
  std::shared_ptr<const OccupancyMap> map_;
  std::shared_ptr<const FloorZones> zones_;
  double sole_length_;
  double sole_width_;
  double separation_;
  double leg_height_;  ///< standing waist height: the legs lie below it
  Eigen::AlignedBox2d floor_;
  ActionSetCrossingRules crossing_rules_;
};

}  // namespace replan
