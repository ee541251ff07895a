/// @file
/// World updates: a frame of tracked obstacles applied to the OccupancyMap, a set of floor zones applied to
/// FloorZones, with one rule for a bad entry wherever the world is filled (planner node, audit node, scenarios).
///
/// A frame lists every tracked obstacle at one instant, so an obstacle missing from it is removed. A frame with one
/// bad entry is therefore dropped whole (the map unchanged, the reason given): taking the rest would read as "that
/// obstacle is gone".
#pragma once

#include <string>
#include <vector>

#include "replan_core/environment/floor_zones.h"
#include "replan_core/environment/obstacle_shape.h"
#include "replan_core/environment/occupancy_map.h"

namespace replan {

/// One tracked obstacle of a frame: its id, shape (own frame) and pose (map frame).
struct ObstacleEntry {
  std::string id;
  ObstacleShape shape;
  ObstaclePose pose;
};

/// Every tracked obstacle at one instant (motion capture, localization, a scenario at a time).
using ObstacleFrame = std::vector<ObstacleEntry>;

/// An obstacle that moved further than the teleport distance between two frames.
struct ObstacleJump {
  std::string id;
  double distance = 0.0;  ///< m
};

/// A valid entry the map could not place (more cells than its limit): that obstacle keeps its last placement.
struct UnplacedObstacle {
  std::string id;
  MapStatus status = MapStatus::kOk;
  std::string error;
};

struct ObstacleFrameResult {
  MapStatus status = MapStatus::kOk;  ///< not kOk: the frame was dropped whole, the map is unchanged
  std::string error;                  ///< why, naming the entry
  bool changed = false;               ///< an obstacle was added, moved, turned or removed
  std::vector<ObstacleJump> teleported;
  std::vector<UnplacedObstacle> unplaced;
};

/// Validates the whole frame (ids non-empty and unique, validateShape, validatePose) before it changes anything;
/// then places the obstacles whose pose changed (by more than 1e-6 m or 1e-6 rad), removes the tracked ones the
/// frame does not list, and reports jumps over `teleport_distance` (m) from the last placement.
ObstacleFrameResult applyObstacleFrame(const ObstacleFrame& frame, double teleport_distance, OccupancyMap* map);

/// Replaces every zone by `zones` when each passes FloorZones::setZone; on the first bad zone `zones_out` is
/// unchanged and `error` names it.
MapStatus applyFloorZones(const std::vector<FloorZone>& zones, FloorZones* zones_out, std::string* error);

}  // namespace replan
