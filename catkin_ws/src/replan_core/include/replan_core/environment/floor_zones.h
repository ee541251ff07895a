/// @file
/// Floor zones: the 2D obstacles, polygons on the floor that the soles must not touch. They stay out of the
/// 3D map, so that stepping next to a wet floor never looks like stepping next to a wall.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "replan_core/common/pose2d.h"
#include "replan_core/environment/obstacle_shape.h"

namespace replan {

struct FloorZone {
  std::string id;
  std::vector<Eigen::Vector2d> polygon;  ///< simple polygon, either winding
};

class FloorZones {
 public:
  /// Adds or replaces a zone. Rejects (map unchanged) an empty id, fewer than 3 vertices, non-finite
  /// vertices or a polygon of zero area.
  MapStatus setZone(const FloorZone& zone, std::string* error = nullptr);
  MapStatus removeZone(const std::string& id);
  void clear() { zones_.clear(); }
  const std::vector<FloorZone>& zones() const { return zones_; }

  /// True when the sole rectangle (length along the foot x axis, width along y) centred at `sole` overlaps a
  /// zone, its edge included. Sets `zone_id` to the first such zone.
  bool soleTouches(const Pose2D& sole, double length, double width, std::string* zone_id = nullptr) const;

 private:
  std::vector<FloorZone> zones_;
};

}  // namespace replan
