/// @file
/// Everything the planner needs that does not change while the robot walks: the robot, its gait, its collision
/// bodies and the swept volumes of the action set (loaded from the cache, or precomputed once and cached).
#pragma once

#include <memory>
#include <string>

#include "replan_core/action_set/action_set.h"
#include "replan_core/gait/walking_pattern_generator.h"
#include "replan_core/swept_volume/robot_bodies.h"
#include "replan_core/swept_volume/swept_volume_set.h"

namespace replan {

struct PlanningSetup {
  std::shared_ptr<const Robot> robot;
  GaitParameters gait;
  std::shared_ptr<const WalkingPatternGenerator> generator;
  std::shared_ptr<const RobotBodies> bodies;
  ActionSetParameters action_params;
  SweptVolumeParameters volume_params;
  std::shared_ptr<const SweptVolumeSet> volumes;
};

/// Loads robot `robot_name` (a model name or a config path) with its default gait, action-set and swept-volume
/// parameters, and the swept volumes from `cache_dir` (precomputed there on a miss; empty = the default cache).
bool loadPlanningSetup(const std::string& robot_name, const std::string& cache_dir, PlanningSetup* setup,
                       std::string* error);

}  // namespace replan
