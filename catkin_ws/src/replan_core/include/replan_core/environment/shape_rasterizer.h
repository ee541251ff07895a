/// @file
/// The cells of a map grid that a posed obstacle occupies.
///
/// A cell counts as occupied when it may intersect the shape: the tests are conservative (a superset of the
/// exact cell/shape overlap, never a subset), so a 1 cm bar still occupies the 2 cm cells it passes through.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

// octomap's key header needs <cstdint> and <cstddef> first.
#include <octomap/OcTreeKey.h>

#include "replan_core/environment/obstacle_shape.h"

namespace replan {

/// A grid key packed into one integer; sorting packed keys sorts cells by x, then y, then z.
inline uint64_t packKey(const octomap::OcTreeKey& k) {
  return (static_cast<uint64_t>(k[0]) << 32) | (static_cast<uint64_t>(k[1]) << 16) | static_cast<uint64_t>(k[2]);
}
inline octomap::OcTreeKey unpackKey(uint64_t p) {
  return octomap::OcTreeKey(static_cast<uint16_t>(p >> 32), static_cast<uint16_t>(p >> 16), static_cast<uint16_t>(p));
}

/// The grid: cell size and key offset of an octomap tree (key = floor(x / resolution) + 2^15).
struct GridSpec {
  double resolution = 0.02;
  int key_offset = 32768;
  double cellCentre(int key) const { return (static_cast<double>(key - key_offset) + 0.5) * resolution; }
  /// False when x falls outside the 16-bit key range.
  bool toKey(double x, int* key) const;
};

/// Fills `cells` with the sorted packed keys of the cells that `shape` at `pose` occupies. Fails with
/// kShapeTooLarge when the shape leaves the key range or would occupy more than `max_cells` cells.
/// The shape must have passed validateShape(). Allocates; not real-time safe.
MapStatus rasterizeShape(const ObstacleShape& shape, const Eigen::Isometry3d& pose, const GridSpec& grid,
                         size_t max_cells, std::vector<uint64_t>* cells, std::string* error);

}  // namespace replan
