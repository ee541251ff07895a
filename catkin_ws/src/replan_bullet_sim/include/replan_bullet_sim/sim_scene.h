/// @file
/// What the simulator takes from a scenario file (DESIGN.md "Scenario file"): the world, the task and its timeline.
#pragma once

#include <string>
#include <vector>

#include "replan_bullet_sim/floor_zone_monitor.h"
#include "replan_bullet_sim/obstacle_script.h"
#include "replan_bullet_sim/simulated_world.h"
#include "replan_core/common/pose2d.h"

namespace replan {
namespace sim {

struct SceneObstacle {
  ObstacleBody body;      ///< shape and initial pose; kinematic when scripted
  ObstacleScript script;  ///< pose over scenario time
  std::string mesh_uri;   ///< for the Obstacle3D message (file://…), meshes only
};

struct ScheduledGoal {
  double t = 0.0;  ///< s of scenario time
  Pose2D goal;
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
  std::vector<ScheduledGoal> goal_changes;
  bool depth_camera = false;
};

}  // namespace sim
}  // namespace replan
