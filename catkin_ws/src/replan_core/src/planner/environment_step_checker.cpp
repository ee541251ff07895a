#include "replan_core/planner/environment_step_checker.h"

#include <limits>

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
      checker_(volumes_, map->fclTree()) {
  // Bounds of every piece, for the quick rejection of moving obstacles far from a step.
  Eigen::Vector3d corners[8];
  for (const VolumePiece& p : volumes_->pieces()) {
    pieceCorners(p, corners);
    for (const Eigen::Vector3d& c : corners) reach_ = std::max(reach_, c.head<2>().norm());
    step_time_ = std::max(step_time_, static_cast<double>(p.t_end));
  }
}

void EnvironmentStepChecker::setMovingObstacles(std::shared_ptr<const MovingObstacles> moving, double from, double to) {
  moving_ = std::move(moving);
  moving_from_ = from;
  moving_to_ = std::max(from, to);
}

bool EnvironmentStepChecker::meetsMovingObstacle(const Footstep& support, int previous_action, int action,
                                                 double lift_off, double* after) const {
  const bool timed = std::isfinite(lift_off);
  const double from = timed ? lift_off : moving_from_, to = timed ? lift_off + step_time_ : moving_to_;
  // Quick rejection: no obstacle's box over the whole window comes within the step's reach.
  bool near = false;
  for (const MovingObstacle& o : moving_->obstacles()) {
    Eigen::Isometry3d pose;
    Eigen::Vector3d half;
    moving_->sweptBox(o, from, to, &pose, &half);
    near = near || (pose.translation().head<2>() - support.pose.position()).norm() <= reach_ + half.norm();
  }
  if (!near) return false;
  // Each piece over its own instants when the step is timed, over the whole window otherwise.
  class MovingTest : public PieceTest {
   public:
    MovingTest(const MovingObstacles& moving, double lift_off, double from, double to, double* after)
        : moving_(moving), lift_off_(lift_off), from_(from), to_(to), after_(after) {}
    bool touches(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half_extents, double t_begin,
                 double t_end) const override {
      const bool timed = std::isfinite(lift_off_);
      const bool hit =
          moving_.boxMayTouch(pose, half_extents, timed ? lift_off_ + t_begin : from_, timed ? lift_off_ + t_end : to_);
      if (hit && after_) *after_ = t_begin;  // the search stops at this piece
      return hit;
    }

   private:
    const MovingObstacles& moving_;
    double lift_off_, from_, to_;
    double* after_;
  };
  return checker_.anyStepPiece(support.pose, support.side, previous_action, action,
                               MovingTest(*moving_, lift_off, from, to, after));
}

StepValidity EnvironmentStepChecker::withMoving(StepValidity v, const Footstep& support, int previous_action,
                                                int action, double lift_off) const {
  if (!v.valid() || !moving_ || moving_->empty()) return v;
  double after = std::numeric_limits<double>::quiet_NaN();
  if (!meetsMovingObstacle(support, previous_action, action, lift_off, &after)) return v;
  StepValidity moving{StepStatus::kMovingObstacle, -1};
  if (std::isfinite(lift_off)) moving.collision_after_s = after;
  return moving;
}

StepValidity EnvironmentStepChecker::checkStep(const Footstep& support, int previous_action, int action) const {
  const StepValidity pre = checkStepPreconditions(support, previous_action, action);
  if (!pre.valid()) return pre;
  return withMoving(validityOf(checker_.check(support.pose, support.side, previous_action, action)), support,
                    previous_action, action, std::numeric_limits<double>::quiet_NaN());
}

StepValidity EnvironmentStepChecker::checkStepAt(const Footstep& support, int previous_action, int action,
                                                 double lift_off) const {
  const StepValidity pre = checkStepPreconditions(support, previous_action, action);
  if (!pre.valid()) return pre;
  return withMoving(validityOf(checker_.check(support.pose, support.side, previous_action, action)), support,
                    previous_action, action, lift_off);
}

StepValidity EnvironmentStepChecker::checkLiftOff(const Footstep& support, int previous_action) const {
  return validityOf(checker_.checkLiftOff(support.pose, support.side, previous_action));
}

StepValidity EnvironmentStepChecker::checkStepAfterLiftOff(const Footstep& support, int previous_action,
                                                           int action) const {
  const StepValidity pre = checkStepPreconditions(support, previous_action, action);
  if (!pre.valid()) return pre;
  return withMoving(validityOf(checker_.checkLanding(support.pose, support.side, action)), support, previous_action,
                    action, std::numeric_limits<double>::quiet_NaN());
}

bool EnvironmentStepChecker::collidingPiece(const Footstep& support, int previous_action, int action,
                                            PieceHit* hit) const {
  return checker_.check(support.pose, support.side, previous_action, action, hit) == StepCheck::kCollision;
}

}  // namespace replan
