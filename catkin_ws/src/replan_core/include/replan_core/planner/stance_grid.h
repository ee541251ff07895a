/// @file
/// Exact nearest-neighbour search over the tree's stances on a uniform grid of their centres. Deterministic (no
/// random pivots), which keeps the planner reproducible for a given seed.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "replan_core/common/pose2d.h"

namespace replan {

class StanceGrid {
 public:
  /// `yaw_weight`: metres per radian in the distance.
  StanceGrid(double cell_size, double yaw_weight) : cell_(cell_size), yaw_weight_(yaw_weight) {}

  void clear();
  void add(const Pose2D& centre, int id);
  /// Id of the stance nearest to `centre` (ties: the lowest id), -1 when empty; `distance` receives the distance.
  /// Ids with a non-zero entry in `skip` (indexed by id, may be shorter than the grid) are passed over.
  int nearest(const Pose2D& centre, double* distance, const std::vector<char>* skip = nullptr) const;
  double distance(const Pose2D& a, const Pose2D& b) const;
  size_t size() const { return points_.size(); }

 private:
  int64_t key(int64_t ix, int64_t iy) const { return (ix << 32) ^ (iy & 0xffffffffLL); }
  double cell_;
  double yaw_weight_;
  std::unordered_map<int64_t, std::vector<int>> cells_;
  std::vector<Pose2D> points_;  ///< by id
  int64_t min_ix_ = 0, max_ix_ = -1, min_iy_ = 0, max_iy_ = -1;
};

}  // namespace replan
