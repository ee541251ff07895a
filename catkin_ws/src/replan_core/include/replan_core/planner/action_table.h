/// @file
/// The action set's geometry relative to the support foot, precomputed once per checker so that ranking every action
/// towards a target costs a few subtractions each.
#pragma once

#include <vector>

#include "replan_core/common/pose2d.h"
#include "replan_core/planner/step_checker.h"

namespace replan {

/// The "stance centre" of a support foot: where the feet centre would be with the other foot parallel beside it.
Pose2D stanceCentre(const Footstep& support, double separation);

class ActionTable {
 public:
  /// `crossing_step_cost`: what a crossing action (CrossingRules::isCrossing) costs on top of 1.
  ActionTable(const StepChecker& checker, double separation, double crossing_step_cost = 0.0);

  int size() const { return static_cast<int>(landing_[0].size()); }
  double separation() const { return separation_; }
  /// Landing pose of `action` in the frame of a support foot on side `support`.
  const Pose2D& relativeLanding(Side support, int action) const { return landing_[idx(support)][action]; }
  /// Stance centre after `action`, in the frame of a support foot on side `support`.
  const Pose2D& relativeCentre(Side support, int action) const { return centre_[idx(support)][action]; }
  /// Swing apex height of `action` (m).
  double apex(int action) const { return apex_[action]; }
  /// Actions that put the swing foot parallel beside the support foot, lowest apex first (may be empty).
  const std::vector<int>& closingActions(Side support) const { return closing_[idx(support)]; }
  /// Largest stance-centre displacement of one step per unit of its cost (m): cost to go >= distance / this.
  double maxCentreAdvance() const { return max_advance_; }
  /// The checker's CrossingRules, once per action (none without rules).
  bool isCrossing(int action) const { return crossing_[action] != 0; }
  bool ownsLiftOff(int action) const { return own_lift_off_[action] != 0; }
  /// Plan cost of one step: 1, plus the crossing cost for a crossing action.
  double stepCost(int action) const { return step_cost_[action]; }
  /// The actions that own their lift-off (may leave a stance whose lift-off collides).
  const std::vector<int>& ownLiftOffActions() const { return own_lift_off_actions_; }
  /// Every crossing action (CrossingRules::isCrossing), in index order.
  const std::vector<int>& crossingActions() const { return crossing_actions_; }

 private:
  static int idx(Side s) { return static_cast<int>(s); }
  double separation_;
  std::vector<Pose2D> landing_[2];
  std::vector<Pose2D> centre_[2];
  std::vector<int> closing_[2];
  std::vector<double> apex_;
  std::vector<char> crossing_, own_lift_off_;
  std::vector<double> step_cost_;
  std::vector<int> own_lift_off_actions_, crossing_actions_;
  double max_advance_ = 0.0;
};

}  // namespace replan
