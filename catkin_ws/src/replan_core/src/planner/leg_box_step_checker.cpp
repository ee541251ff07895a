#include "replan_core/planner/leg_box_step_checker.h"

namespace replan {

namespace {
constexpr double kFloorClearance = 0.01;  // m, as for the stance boxes
}  // namespace

LegBoxStepChecker::LegBoxStepChecker(std::shared_ptr<const ActionSet> actions, std::shared_ptr<const OccupancyMap> map,
                                     std::shared_ptr<const FloorZones> zones, const RobotConfig& robot,
                                     const Eigen::AlignedBox2d& floor_bounds, double margin)
    : ActionSetStepChecker(std::move(actions), std::move(map), std::move(zones), robot, floor_bounds),
      margin_(margin) {}

StepValidity LegBoxStepChecker::checkStep(const Footstep& support, int previous_action, int action) const {
  const StepValidity pre = checkStepPreconditions(support, previous_action, action);
  if (!pre.valid()) return pre;
  // Soles in the support frame: the support at the origin, the swing foot where the previous action left it
  // (support = lift-off pose composed with the previous landing) and where this action lands it.
  const Side swing = otherSide(support.side);
  const Pose2D lift_off = actions_->relativeLanding(swing, previous_action).relative(Pose2D());
  const Pose2D land = actions_->relativeLanding(support.side, action);
  Eigen::AlignedBox2d box;
  for (const Pose2D& sole : {Pose2D(), lift_off, land}) {
    for (double sx : {-0.5, 0.5})
      for (double sy : {-0.5, 0.5})
        box.extend(sole.compose(Pose2D(sx * sole_length_, sy * sole_width_, 0.0)).position());
  }
  const Eigen::Vector2d c = box.center();
  const double h = leg_height_ - kFloorClearance;
  const Eigen::Isometry3d pose = support.pose.compose(Pose2D(c.x(), c.y(), 0.0)).toIsometry(kFloorClearance + 0.5 * h);
  const Eigen::Vector3d size(box.sizes().x() + 2.0 * margin_, box.sizes().y() + 2.0 * margin_, h);
  if (boxCollides(pose, size)) return {StepStatus::kCollision, -1};
  return {};
}

}  // namespace replan
