/// @file
/// Baseline (b) of the planner benchmark: one bounding box around the legs for the whole step. In the support
/// sole's frame it encloses the support sole, the swing sole where it lifts off and where it lands, from the floor
/// to the waist. Conservative and one query per step, but it can never step over anything.
#pragma once

#include "replan_core/planner/action_set_step_checker.h"

namespace replan {

class LegBoxStepChecker : public ActionSetStepChecker {
 public:
  LegBoxStepChecker(std::shared_ptr<const ActionSet> actions, std::shared_ptr<const OccupancyMap> map,
                    std::shared_ptr<const FloorZones> zones, const RobotConfig& robot,
                    const Eigen::AlignedBox2d& floor_bounds, double margin = 0.015);

  StepValidity checkStep(const Footstep& support, int previous_action, int action) const override;

 private:
  double margin_;
};

}  // namespace replan
