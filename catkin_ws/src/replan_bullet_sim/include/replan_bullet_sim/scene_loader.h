/// @file
/// Reads a scenario file with replan_core's loader (which reports unknown keys, bad values, missing meshes and NaN
/// with file, line and key) and adds the simulator's bodies.
#pragma once

#include <string>

#include "replan_bullet_sim/sim_scene.h"
#include "replan_core/scenario/scenario.h"

namespace replan {
namespace sim {

/// The physics body of a scenario obstacle: kinematic when scripted.
SceneObstacle toSceneObstacle(const ScenarioObstacle& obstacle);

/// The simulator's view of a loaded scenario: the scenario itself and its obstacles' bodies.
SimScene toSimScene(const Scenario& scenario);

/// loadScenario() + toSimScene(). False with the loader's message (file, line, key) on any error.
bool loadSimScene(const std::string& path, SimScene* scene, std::string* error);

}  // namespace sim
}  // namespace replan
