/// @file
/// Baseline (a) of the planner benchmark: the model of ROS humanoid_navigation's footstep_planner. The 3D map is
/// projected onto a 2D occupancy grid (any occupied cell up to the robot's height blocks its column) and a step is
/// valid when the landing sole's footprint is free. The swing and the body are never checked, so it steps "over"
/// walls and walks under tables.
#pragma once

#include <vector>

#include "replan_core/planner/action_set_step_checker.h"

namespace replan {

class FootprintStepChecker : public ActionSetStepChecker {
 public:
  FootprintStepChecker(std::shared_ptr<const ActionSet> actions, std::shared_ptr<const OccupancyMap> map,
                       std::shared_ptr<const FloorZones> zones, const RobotConfig& robot,
                       const Eigen::AlignedBox2d& floor_bounds, double max_height = 2.0);

  StepValidity checkStep(const Footstep& support, int previous_action, int action) const override;
  StepValidity checkStance(const Footstep& left, const Footstep& right) const override;
  /// Re-projects the map (call after map updates).
  void project();
  bool blocked(const Eigen::Vector2d& p) const;

 private:
  StepValidity footprint(const Footstep& f) const;
  double max_height_;
  double resolution_;
  int nx_ = 0, ny_ = 0;
  std::vector<uint8_t> grid_;
};

}  // namespace replan
