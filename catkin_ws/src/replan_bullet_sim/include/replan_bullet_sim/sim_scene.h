/// @file
/// What the simulator takes from a scenario file (DESIGN.md "Scenario file"): the world, the task and its timeline.
#pragma once

#include <string>
#include <vector>

#include "replan_bullet_sim/floor_zone_monitor.h"
#include "replan_bullet_sim/simulated_world.h"
#include "replan_core/common/pose2d.h"
#include "replan_core/scenario/scenario.h"

namespace replan {
namespace sim {

struct SceneObstacle {
  ObstacleBody body;        ///< shape and initial pose; kinematic when scripted
  ScenarioObstacle motion;  ///< the scenario's obstacle: poseAt(t) over scenario time
  std::string mesh_uri;     ///< for the Obstacle3D message (file://…), meshes only
};

struct SimScene {
  std::string name = "robot_only";
  std::string robot = "hrp2c";
  Pose2D start;
  Pose2D goal;
  double tolerance_xy = 0.10;
  double tolerance_yaw = 0.15;
  double time_limit = 120.0;
  std::vector<SceneObstacle> obstacles;
  std::vector<FloorZonePolygon> floor_zones;
  std::vector<GoalChange> goal_changes;  ///< replan::GoalChange, times in scenario time
  bool depth_camera = false;
  bool motion_capture = true;  ///< false: the obstacles are not published on the motion-capture flow
};

}  // namespace sim
}  // namespace replan
