/// @file
/// A scenario's world at one instant, as the planner sees it: the tracked obstacles in an OccupancyMap, the floor
/// zones, and the floor bounds (scenario files have no map size: the bounds enclose start, goal and obstacles).
#pragma once

#include <memory>
#include <string>

#include "replan_core/environment/floor_zones.h"
#include "replan_core/environment/occupancy_map.h"
#include "replan_core/scenario/scenario.h"

namespace replan {

struct ScenarioWorld {
  std::shared_ptr<OccupancyMap> map;
  std::shared_ptr<FloorZones> zones;
  Eigen::AlignedBox2d floor;
};

/// The shape of a scenario obstacle (meshes are loaded and scaled).
MapStatus scenarioObstacleShape(const ScenarioObstacle& obstacle, ObstacleShape* shape, std::string* error);
/// Floor bounds: start, goal, goal changes and every obstacle's footprint at any time, grown by `margin`.
Eigen::AlignedBox2d scenarioFloorBounds(const Scenario& scenario, double margin);
/// Builds the world at time `t` (s since the start signal). Fails on the first rejected obstacle or zone.
MapStatus buildScenarioWorld(const Scenario& scenario, double t, const OccupancyMapParameters& map_params,
                             double floor_margin, ScenarioWorld* world, std::string* error);

}  // namespace replan
