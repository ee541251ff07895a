/// @file
/// Floor zones ("artificial obstacles", 2D polygons): a violation is a foot on the floor whose sole rectangle
/// overlaps a zone. Each (foot, zone) touchdown counts once, however long the foot stays.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "replan_core/scenario/scenario.h"

namespace replan {
namespace sim {

/// True when the sole rectangle (centre pose, length along its x, width along its y) overlaps the polygon.
bool soleOverlapsPolygon(const Eigen::Isometry3d& sole, double length, double width,
                         const std::vector<Eigen::Vector2d>& polygon);

class FloorZoneMonitor {
 public:
  FloorZoneMonitor(std::vector<FloorZoneSpec> zones, double sole_length, double sole_width);
  /// One update per physics step: sole poses and whether each foot bears weight, by Side. Returns new violations.
  int update(double t, const Eigen::Isometry3d soles[2], const bool on_floor[2]);
  int violations() const { return violations_; }
  const std::vector<FloorZoneSpec>& zones() const { return zones_; }
  /// "left foot on wet_floor at t=12.30 s" for each violation.
  const std::vector<std::string>& log() const { return log_; }

 private:
  std::vector<FloorZoneSpec> zones_;
  double length_, width_;
  std::vector<char> inside_;  ///< by foot * zones + zone
  int violations_ = 0;
  std::vector<std::string> log_;
};

}  // namespace sim
}  // namespace replan
