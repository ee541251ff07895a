#include "replan_core/planner/action_table.h"

#include <algorithm>
#include <cmath>

#include "replan_core/crossing/crossing_rules.h"

namespace replan {

namespace {
// A closing action may miss the exact side-by-side stance by this much (the set is a grid).
constexpr double kClosingPositionTolerance = 0.015;  // m
constexpr double kClosingYawTolerance = 0.03;        // rad
}  // namespace

Pose2D stanceCentre(const Footstep& support, double separation) {
  return support.pose.compose(Pose2D(0.0, -sideSign(support.side) * 0.5 * separation, 0.0));
}

ActionTable::ActionTable(const StepChecker& checker, double separation, double crossing_step_cost)
    : separation_(separation) {
  const int n = checker.actionCount();
  const CrossingRules* rules = checker.crossingRules();
  crossing_.resize(n);
  own_lift_off_.resize(n);
  step_cost_.resize(n);
  for (int a = 0; a < n; ++a) {
    crossing_[a] = rules && rules->isCrossing(a) ? 1 : 0;
    own_lift_off_[a] = rules && rules->ownsLiftOff(a) ? 1 : 0;
    step_cost_[a] = 1.0 + (crossing_[a] ? crossing_step_cost : 0.0);
    if (own_lift_off_[a]) own_lift_off_actions_.push_back(a);
    if (crossing_[a]) crossing_actions_.push_back(a);
  }
  for (Side s : {Side::kLeft, Side::kRight}) {
    Footstep origin;
    origin.side = s;
    const Pose2D support_centre = stanceCentre(origin, separation);
    auto& landing = landing_[idx(s)];
    auto& centre = centre_[idx(s)];
    landing.resize(n);
    centre.resize(n);
    std::vector<std::pair<double, int>> closing;  // (apex, action)
    const Pose2D beside(0.0, -sideSign(s) * separation, 0.0);
    std::vector<double> apex(n);
    for (int a = 0; a < n; ++a) {
      const Footstep l = checker.landing(origin, a);
      landing[a] = l.pose;
      centre[a] = stanceCentre(l, separation);
      apex[a] = l.apex_height;
      max_advance_ = std::max(
          max_advance_, std::hypot(centre[a].x - support_centre.x, centre[a].y - support_centre.y) / step_cost_[a]);
      // A crossing prep lands beside too, but its volume holds its swing only after a long forward step, and a lead
      // must follow it: never a closing step.
      if (!crossing_[a] && std::hypot(l.pose.x - beside.x, l.pose.y - beside.y) <= kClosingPositionTolerance &&
          std::abs(wrapAngle(l.pose.yaw)) <= kClosingYawTolerance) {
        const double error = std::hypot(l.pose.x - beside.x, l.pose.y - beside.y) + std::abs(wrapAngle(l.pose.yaw));
        closing.emplace_back(apex[a] + 1e-3 * error, a);
      }
    }
    apex_ = apex;
    std::sort(closing.begin(), closing.end());
    for (const auto& c : closing) closing_[idx(s)].push_back(c.second);
  }
}

}  // namespace replan
