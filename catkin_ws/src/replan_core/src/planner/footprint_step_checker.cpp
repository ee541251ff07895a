#include "replan_core/planner/footprint_step_checker.h"

#include <cmath>

namespace replan {

FootprintStepChecker::FootprintStepChecker(std::shared_ptr<const ActionSet> actions,
                                           std::shared_ptr<const OccupancyMap> map,
                                           std::shared_ptr<const FloorZones> zones, const RobotConfig& robot,
                                           const Eigen::AlignedBox2d& floor_bounds, double max_height)
    : ActionSetStepChecker(std::move(actions), std::move(map), std::move(zones), robot, floor_bounds),
      max_height_(max_height),
      resolution_(map_->resolution()) {
  project();
}

void FootprintStepChecker::project() {
  nx_ = static_cast<int>(std::ceil(floor_.sizes().x() / resolution_)) + 1;
  ny_ = static_cast<int>(std::ceil(floor_.sizes().y() / resolution_)) + 1;
  grid_.assign(static_cast<size_t>(nx_) * ny_, 0);
  const octomap::OcTree& tree = map_->octree();
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double half = 0.5 * it.getSize();
    if (it.getZ() - half > max_height_ || it.getZ() + half < 0.0) continue;
    // A pruned leaf covers several grid cells.
    for (double x = it.getX() - half + 0.5 * resolution_; x < it.getX() + half; x += resolution_) {
      for (double y = it.getY() - half + 0.5 * resolution_; y < it.getY() + half; y += resolution_) {
        const int ix = static_cast<int>(std::floor((x - floor_.min().x()) / resolution_));
        const int iy = static_cast<int>(std::floor((y - floor_.min().y()) / resolution_));
        if (ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_) grid_[static_cast<size_t>(iy) * nx_ + ix] = 1;
      }
    }
  }
}

bool FootprintStepChecker::blocked(const Eigen::Vector2d& p) const {
  const int ix = static_cast<int>(std::floor((p.x() - floor_.min().x()) / resolution_));
  const int iy = static_cast<int>(std::floor((p.y() - floor_.min().y()) / resolution_));
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return true;
  return grid_[static_cast<size_t>(iy) * nx_ + ix] != 0;
}

StepValidity FootprintStepChecker::footprint(const Footstep& f) const {
  // Sample the sole at the grid resolution, edges included.
  const int nl = static_cast<int>(std::ceil(sole_length_ / resolution_));
  const int nw = static_cast<int>(std::ceil(sole_width_ / resolution_));
  for (int i = 0; i <= nl; ++i) {
    for (int j = 0; j <= nw; ++j) {
      const Pose2D p =
          f.pose.compose(Pose2D((i / double(nl) - 0.5) * sole_length_, (j / double(nw) - 0.5) * sole_width_, 0.0));
      if (blocked(p.position())) return {StepStatus::kCollision, -1};
    }
  }
  return {};
}

StepValidity FootprintStepChecker::checkStep(const Footstep& support, int previous_action, int action) const {
  const StepValidity pre = checkStepPreconditions(support, previous_action, action);
  if (!pre.valid()) return pre;
  return footprint(landing(support, action));
}

StepValidity FootprintStepChecker::checkStance(const Footstep& left, const Footstep& right) const {
  for (const Footstep* f : {&left, &right}) {
    StepValidity v = checkPlacement(*f);
    if (v.valid()) v = footprint(*f);
    if (!v.valid()) return v;
  }
  return {};
}

}  // namespace replan
