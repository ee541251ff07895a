#include "replan_core/planner/action_set_step_checker.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>

#include "replan_core/gait/support_polygon.h"
#include "replan_core/planner/cost_to_go.h"

namespace replan {

namespace {
// The robot's top over its walking waist height (HRP-2: 1.54 m over 0.70 m): obstacles above it are overhead.
constexpr double kBodyTopPerWaist = 2.2;
}  // namespace

bool ActionSetStepChecker::fieldRaster(FieldRaster* raster) const {
  rasterizeWorld(*map_, zones_.get(), kBodyTopPerWaist * leg_height_, raster);
  return true;
}

namespace {
// Boxes standing on the floor start this far above it, so that cells of the floor itself never count.
constexpr double kFloorClearance = 0.01;  // m
}  // namespace

ActionSetStepChecker::ActionSetStepChecker(std::shared_ptr<const ActionSet> actions,
                                           std::shared_ptr<const OccupancyMap> map,
                                           std::shared_ptr<const FloorZones> zones, const RobotConfig& robot,
                                           const Eigen::AlignedBox2d& floor_bounds)
    : actions_(std::move(actions)),
      map_(std::move(map)),
      zones_(std::move(zones)),
      sole_length_(robot.sole_length),
      sole_width_(robot.sole_width),
      separation_(robot.feet_separation),
      leg_height_(robot.standing_waist_height),
      floor_(floor_bounds),
      crossing_rules_(actions_) {}

Footstep ActionSetStepChecker::landing(const Footstep& support, int action) const {
  return actions_->apply(support.pose, support.side, action);
}

StepValidity ActionSetStepChecker::checkPlacement(const Footstep& foot) const {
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

StepValidity ActionSetStepChecker::checkStepPreconditions(const Footstep& support, int previous_action,
                                                          int action) const {
  if (!support.pose.isFinite()) return {StepStatus::kNonFinite, -1};
  if (!actions_->valid(action) || !actions_->valid(previous_action)) return {StepStatus::kUnreachable, -1};
  if (!actions_->canFollow(previous_action, action)) return {StepStatus::kUnreachable, -1};
  const Footstep to = landing(support, action);
  // The swing foot starts where `previous_action` landed the support from: the two actions can each be walkable and
  // still make the swing foot cut through the stance sole on its way (a wide turned landing after a wide turned
  // support); the gait refuses that pair.
  const Pose2D from =
      support.pose.compose(actions_->relativeLanding(otherSide(support.side), previous_action).relative(Pose2D()));
  if (swingCutsThroughStance(support.pose, from, to.pose, sole_length_, sole_width_))
    return {StepStatus::kUnreachable, -1};
  return checkPlacement(to);
}

bool ActionSetStepChecker::boxCollides(const Eigen::Isometry3d& pose, const Eigen::Vector3d& size) const {
  const fcl::Box<double> box(size);
  fcl::CollisionRequest<double> request;
  fcl::CollisionResult<double> result;
  fcl::collide(&box, pose, map_->fclTree().get(), fcl::Transform3d::Identity(), request, result);
  return result.isCollision();
}

StepValidity ActionSetStepChecker::checkStance(const Footstep& left, const Footstep& right) const {
  for (const Footstep* f : {&left, &right}) {
    const StepValidity placed = checkPlacement(*f);
    if (!placed.valid()) return placed;
    // The standing leg stays within its sole's footprint up to the waist (conservative for a stance check).
    const double h = leg_height_ - kFloorClearance;
    if (boxCollides(f->pose.toIsometry(kFloorClearance + 0.5 * h), Eigen::Vector3d(sole_length_, sole_width_, h))) {
      return {StepStatus::kCollision, -1};
    }
  }
  return {};
}

int ActionSetStepChecker::stanceAction(const Footstep& support, const Footstep& other) const {
  // `support` landed from `other`: its pose relative to `other`, mirrored into the set's left-swing convention.
  Pose2D rel = other.pose.relative(support.pose);
  if (support.side == Side::kRight) rel = Pose2D(rel.x, -rel.y, -rel.yaw);
  const double lowest = actions_->apexLevels().empty() ? 0.0 : actions_->apexLevels().front();
  return actions_->nearest(rel, lowest);
}

}  // namespace replan
