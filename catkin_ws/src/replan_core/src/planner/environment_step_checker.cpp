#include "replan_core/planner/environment_step_checker.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>

namespace replan {

namespace {
// The standing-leg box starts this far above the floor, so that cells of the floor itself never count.
constexpr double kFloorClearance = 0.01;  // m
}  // namespace

EnvironmentStepChecker::EnvironmentStepChecker(std::shared_ptr<const SweptVolumeSet> volumes,
                                               std::shared_ptr<const OccupancyMap> map,
                                               std::shared_ptr<const FloorZones> zones, const RobotConfig& robot,
                                               const Eigen::AlignedBox2d& floor_bounds)
    : volumes_(std::move(volumes)),
      map_(std::move(map)),
      zones_(std::move(zones)),
      checker_(volumes_, map_->fclTree()),
      sole_length_(robot.sole_length),
      sole_width_(robot.sole_width),
      separation_(robot.feet_separation),
      leg_height_(robot.standing_waist_height),
      floor_(floor_bounds) {}

Footstep EnvironmentStepChecker::landing(const Footstep& support, int action) const {
  return volumes_->actions().apply(support.pose, support.side, action);
}

StepValidity EnvironmentStepChecker::checkPlacement(const Footstep& foot) const {
  if (!foot.pose.isFinite()) return {StepStatus::kNonFinite, -1};
  for (double sx : {-0.5, 0.5}) {
    for (double sy : {-0.5, 0.5}) {
      const Pose2D corner = foot.pose.compose(Pose2D(sx * sole_length_, sy * sole_width_, 0.0));
      if (!floor_.contains(corner.position())) return {StepStatus::kOffFloor, -1};
    }
  }
  if (zones_ && zones_->soleTouches(foot.pose, sole_length_, sole_width_)) return {StepStatus::kFloorZone, -1};
  return {};
}

StepValidity EnvironmentStepChecker::checkStep(const Footstep& support, int previous_action, int action) const {
  if (!support.pose.isFinite()) return {StepStatus::kNonFinite, -1};
  if (action < 0 || action >= actionCount() || previous_action < 0 || previous_action >= actionCount()) {
    return {StepStatus::kUnreachable, -1};
  }
  const StepValidity placed = checkPlacement(landing(support, action));
  if (!placed.valid()) return placed;
  switch (checker_.check(support.pose, support.side, previous_action, action)) {
    case StepCheck::kFree:
      return {};
    case StepCheck::kCollision:
      return {StepStatus::kCollision, -1};
    case StepCheck::kUnknownAction:
      return {StepStatus::kUnreachable, -1};
    case StepCheck::kNonFinitePose:
      return {StepStatus::kNonFinite, -1};
  }
  return {StepStatus::kUnreachable, -1};
}

bool EnvironmentStepChecker::collidingPiece(const Footstep& support, int previous_action, int action,
                                            PieceHit* hit) const {
  return checker_.check(support.pose, support.side, previous_action, action, hit) == StepCheck::kCollision;
}

StepValidity EnvironmentStepChecker::checkStance(const Footstep& left, const Footstep& right) const {
  for (const Footstep* f : {&left, &right}) {
    const StepValidity placed = checkPlacement(*f);
    if (!placed.valid()) return placed;
    // The standing leg stays within its sole's footprint up to the waist (conservative for a stance check).
    const double h = leg_height_ - kFloorClearance;
    const fcl::Box<double> box(sole_length_, sole_width_, h);
    const Eigen::Isometry3d pose = f->pose.toIsometry(kFloorClearance + 0.5 * h);
    fcl::CollisionRequest<double> request;
    fcl::CollisionResult<double> result;
    fcl::collide(&box, pose, map_->fclTree().get(), fcl::Transform3d::Identity(), request, result);
    if (result.isCollision()) return {StepStatus::kCollision, -1};
  }
  return {};
}

int EnvironmentStepChecker::stanceAction(const Footstep& support, const Footstep& other) const {
  // `support` landed from `other`: its pose relative to `other`, mirrored into the set's left-swing convention.
  Pose2D rel = other.pose.relative(support.pose);
  if (support.side == Side::kRight) rel = Pose2D(rel.x, -rel.y, -rel.yaw);
  const ActionSet& actions = volumes_->actions();
  const double lowest = actions.apexLevels().empty() ? 0.0 : actions.apexLevels().front();
  return actions.nearest(rel, lowest);
}

}  // namespace replan
