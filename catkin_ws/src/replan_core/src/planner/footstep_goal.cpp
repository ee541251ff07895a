#include "replan_core/planner/footstep_goal.h"

#include <cmath>
#include <limits>

#include "replan_core/planner/action_table.h"
#include "replan_core/planner/footstep_state_space.h"

namespace replan {

FootstepGoal::FootstepGoal(const ompl::base::SpaceInformationPtr& si, const Pose2D& goal, double tolerance_xy,
                           double tolerance_yaw, double separation)
    : ompl::base::GoalSampleableRegion(si),
      goal_(goal),
      tolerance_xy_(tolerance_xy),
      tolerance_yaw_(tolerance_yaw),
      separation_(separation) {
  setThreshold(tolerance_xy);
}

double FootstepGoal::error(const Pose2D& centre) const {
  return std::hypot(centre.x - goal_.x, centre.y - goal_.y) / tolerance_xy_ +
         std::abs(wrapAngle(centre.yaw - goal_.yaw)) / tolerance_yaw_;
}

bool FootstepGoal::accepts(const Pose2D& centre) const {
  return std::hypot(centre.x - goal_.x, centre.y - goal_.y) <= tolerance_xy_ &&
         std::abs(wrapAngle(centre.yaw - goal_.yaw)) <= tolerance_yaw_;
}

double FootstepGoal::distanceGoal(const ompl::base::State* st) const {
  const Pose2D c = stanceCentre(stateToFootstep(st), separation_);
  if (std::abs(wrapAngle(c.yaw - goal_.yaw)) > tolerance_yaw_) return std::numeric_limits<double>::infinity();
  return std::hypot(c.x - goal_.x, c.y - goal_.y);
}

bool FootstepGoal::isSatisfied(const ompl::base::State* st, double* distance) const {
  const double d = distanceGoal(st);
  if (distance) *distance = d;
  return d <= tolerance_xy_;
}

void FootstepGoal::sampleGoal(ompl::base::State* st) const {
  Footstep f;
  f.side = (next_side_++ % 2 == 0) ? Side::kLeft : Side::kRight;
  f.pose = goal_.compose(Pose2D(0.0, sideSign(f.side) * 0.5 * separation_, 0.0));
  footstepToState(f, st);
}

}  // namespace replan
