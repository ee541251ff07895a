/// @file
/// Reads a scenario file with replan_core's loader (which reports unknown keys, bad values, missing meshes and NaN
/// with file, line and key) and turns it into the simulator's scene.
#pragma once

#include <string>

#include "replan_bullet_sim/sim_scene.h"
#include "replan_core/scenario/scenario.h"

namespace replan {
namespace sim {

/// The simulator's view of a loaded scenario. Scripted obstacles become kinematic bodies.
SimScene toSimScene(const Scenario& scenario);

/// loadScenario() + toSimScene(). False with the loader's message (file, line, key) on any error.
bool loadSimScene(const std::string& path, SimScene* scene, std::string* error);

}  // namespace sim
}  // namespace replan
