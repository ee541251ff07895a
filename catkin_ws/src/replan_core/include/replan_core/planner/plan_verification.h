/// @file
/// Independent checks of a finished plan: every step again under the planner's own step check, and the real
/// motion — the gait's trajectory for the plan, the robot's link geometry sampled every 1 ms — against the map
/// (the exact reference of the benchmarks).
#pragma once

#include <string>
#include <vector>

#include "replan_core/environment/occupancy_map.h"
#include "replan_core/gait/walking_pattern_generator.h"
#include "replan_core/planner/footstep_planner.h"
#include "replan_core/swept_volume/robot_bodies.h"

namespace replan {

struct PlanVerification {
  bool steps_valid = true;  ///< every step passes the step checker used for verification
  int first_invalid_step = -1;
  StepStatus first_invalid_status = StepStatus::kValid;
  bool motion_checked = false;  ///< the gait produced a trajectory and it was sampled
  bool motion_free = false;     ///< no link touches an occupied cell at any 1 ms sample
  double motion_hit_t = -1.0;   ///< s since the trajectory start, first colliding instant
  std::string motion_hit_body;
  GaitStatus gait_status = GaitStatus::kOk;
  std::string gait_error;
  bool collisionFree() const { return steps_valid && motion_checked && motion_free; }
};

/// Re-checks `steps` (from the stance of `request`) with `checker`.
void verifySteps(const StepChecker& checker, const PlanRequest& request, const std::vector<PlannedStep>& steps,
                 PlanVerification* out);
/// Samples an existing trajectory's steps from step index `first_step` on (see verifyMotion).
bool trajectoryCollides(const LowerBodyTrajectory& trajectory, std::shared_ptr<const RobotBodies> bodies,
                        const OccupancyMap& map, double double_support, size_t first_step, double period, double* t_hit,
                        std::string* body);
/// Generates the walk of `steps` from a standing stance (the request's feet) and samples its link geometry every
/// `period` s over each step's span against `map`.
void verifyMotion(const WalkingPatternGenerator& generator, std::shared_ptr<const RobotBodies> bodies,
                  const OccupancyMap& map, const PlanRequest& request, const std::vector<PlannedStep>& steps,
                  double period, PlanVerification* out, LowerBodyTrajectory* trajectory = nullptr);

}  // namespace replan
