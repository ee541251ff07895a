#include "replan_core/planner/environment_step_checker.h"

namespace replan {

namespace {
// The volume set owns its action set; the base class shares it without copying.
std::shared_ptr<const ActionSet> actionsOf(const std::shared_ptr<const SweptVolumeSet>& volumes) {
  return std::shared_ptr<const ActionSet>(volumes, &volumes->actions());
}

StepValidity validityOf(StepCheck check) {
  switch (check) {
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
}  // namespace

EnvironmentStepChecker::EnvironmentStepChecker(std::shared_ptr<const SweptVolumeSet> volumes,
                                               std::shared_ptr<const OccupancyMap> map,
                                               std::shared_ptr<const FloorZones> zones, const RobotConfig& robot,
                                               const Eigen::AlignedBox2d& floor_bounds)
    : ActionSetStepChecker(actionsOf(volumes), map, std::move(zones), robot, floor_bounds),
      volumes_(std::move(volumes)),
      checker_(volumes_, map->fclTree()) {}

StepValidity EnvironmentStepChecker::checkStep(const Footstep& support, int previous_action, int action) const {
  const StepValidity pre = checkStepPreconditions(support, previous_action, action);
  if (!pre.valid()) return pre;
  return validityOf(checker_.check(support.pose, support.side, previous_action, action));
}

StepValidity EnvironmentStepChecker::checkLiftOff(const Footstep& support, int previous_action) const {
  return validityOf(checker_.checkLiftOff(support.pose, support.side, previous_action));
}

StepValidity EnvironmentStepChecker::checkStepAfterLiftOff(const Footstep& support, int previous_action,
                                                           int action) const {
  const StepValidity pre = checkStepPreconditions(support, previous_action, action);
  if (!pre.valid()) return pre;
  return validityOf(checker_.checkLanding(support.pose, support.side, action));
}

bool EnvironmentStepChecker::collidingPiece(const Footstep& support, int previous_action, int action,
                                            PieceHit* hit) const {
  return checker_.check(support.pose, support.side, previous_action, action, hit) == StepCheck::kCollision;
}

}  // namespace replan
