/// @file
/// The scenario as the simulator runs it (docs/DESIGN.md "Scenario file (YAML)"): replan_core's Scenario, loaded and
/// validated by its loader, extended with what only the simulator needs, each obstacle's physics body.
#pragma once

#include <string>
#include <vector>

#include "replan_bullet_sim/simulated_world.h"
#include "replan_core/scenario/scenario.h"

namespace replan {
namespace sim {

/// A scenario obstacle as the simulator builds it; its description and scripted motion stay in
/// Scenario::obstacles at the same index.
struct SceneObstacle {
  ObstacleBody body;     ///< shape and initial pose; kinematic when scripted
  std::string mesh_uri;  ///< for the Obstacle3D message (file://…), meshes only
};

struct SimScene : Scenario {
  SimScene() { name = "robot_only"; }        // without a scenario file: the robot alone on the floor
  std::vector<SceneObstacle> sim_obstacles;  ///< by index of Scenario::obstacles
};

}  // namespace sim
}  // namespace replan
