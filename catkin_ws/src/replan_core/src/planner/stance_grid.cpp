#include "replan_core/planner/stance_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace replan {

void StanceGrid::clear() {
  cells_.clear();
  points_.clear();
  min_ix_ = min_iy_ = 0;
  max_ix_ = max_iy_ = -1;
}

double StanceGrid::distance(const Pose2D& a, const Pose2D& b) const {
  const double dx = a.x - b.x, dy = a.y - b.y;  // sqrt rather than std::hypot: called for every stance visited
  return std::sqrt(dx * dx + dy * dy) + yaw_weight_ * std::abs(wrapAngle(a.yaw - b.yaw));
}

void StanceGrid::add(const Pose2D& centre, int id) {
  const int64_t ix = static_cast<int64_t>(std::floor(centre.x / cell_));
  const int64_t iy = static_cast<int64_t>(std::floor(centre.y / cell_));
  if (points_.empty()) {
    min_ix_ = max_ix_ = ix;
    min_iy_ = max_iy_ = iy;
  } else {
    min_ix_ = std::min(min_ix_, ix);
    max_ix_ = std::max(max_ix_, ix);
    min_iy_ = std::min(min_iy_, iy);
    max_iy_ = std::max(max_iy_, iy);
  }
  if (static_cast<size_t>(id) >= points_.size()) points_.resize(id + 1);
  points_[id] = centre;
  cells_[key(ix, iy)].push_back(id);
}

int StanceGrid::nearest(const Pose2D& centre, double* distance_out, const std::vector<char>* skip) const {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  if (points_.empty()) {
    if (distance_out) *distance_out = best_d;
    return -1;
  }
  const int64_t cx = static_cast<int64_t>(std::floor(centre.x / cell_));
  const int64_t cy = static_cast<int64_t>(std::floor(centre.y / cell_));
  // Rings of cells around the query; everything in ring r is at least (r - 1) cells away.
  const int64_t max_r =
      std::max({std::abs(cx - min_ix_), std::abs(cx - max_ix_), std::abs(cy - min_iy_), std::abs(cy - max_iy_)});
  // Rings closer than the occupied cells' bounding box hold nothing.
  const int64_t r0 = std::max<int64_t>({0, min_ix_ - cx, cx - max_ix_, min_iy_ - cy, cy - max_iy_});
  for (int64_t r = r0; r <= max_r; ++r) {
    if (best >= 0 && best_d <= (r - 1) * cell_) break;
    // The ring's perimeter only: its top and bottom rows, then the two side columns between them.
    auto visit = [&](int64_t ix, int64_t iy) {
      auto it = cells_.find(key(ix, iy));
      if (it == cells_.end()) return;
      for (int id : it->second) {
        if (skip && static_cast<size_t>(id) < skip->size() && (*skip)[static_cast<size_t>(id)]) continue;
        const double d = distance(centre, points_[id]);
        if (d < best_d || (d == best_d && id < best)) {
          best_d = d;
          best = id;
        }
      }
    };
    // Cells outside the occupied cells' bounding box hold nothing: a query far from the tree (the global samples)
    // would otherwise look up every cell of rings many metres long.
    const int64_t x_lo = std::max(cx - r, min_ix_), x_hi = std::min(cx + r, max_ix_);
    const int64_t y_lo = std::max(cy - r + 1, min_iy_), y_hi = std::min(cy + r - 1, max_iy_);
    const bool bottom = cy - r >= min_iy_ && cy - r <= max_iy_, top = r > 0 && cy + r >= min_iy_ && cy + r <= max_iy_;
    for (int64_t ix = x_lo; ix <= x_hi; ++ix) {
      if (bottom) visit(ix, cy - r);
      if (top) visit(ix, cy + r);
    }
    const bool left = cx - r >= min_ix_ && cx - r <= max_ix_, right = r > 0 && cx + r >= min_ix_ && cx + r <= max_ix_;
    for (int64_t iy = y_lo; iy <= y_hi; ++iy) {
      if (left) visit(cx - r, iy);
      if (right) visit(cx + r, iy);
    }
  }
  if (distance_out) *distance_out = best_d;
  return best;
}

}  // namespace replan
