/// @file
/// The planner's crossing extension: when no regular step leaves a stance towards a target ahead, a crossing
/// (action_set.h: prep, lead, trail) over what blocks. Directed sampling alone almost never strings the three: the
/// prep makes no progress towards the target, and the lead has a window of a few cm.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "replan_core/planner/action_table.h"
#include "replan_core/planner/step_checker.h"

namespace replan {

/// The three steps of a crossing, with their landings.
struct CrossingSteps {
  Footstep beside, over, after;  ///< landings of the prep, the lead and the trail
  int prep = -1, lead = -1, trail = -1;
};

class CrossingSearch {
 public:
  /// `checker` and `table` as the planner's (the table built from that checker).
  CrossingSearch(std::shared_ptr<const StepChecker> checker, std::shared_ptr<const ActionTable> table);

  /// After a landing by `action` whose lift-off collides: can an action that owns its lift-off still leave?
  bool ownLiftOffFollows(int action) const;
  /// A crossing from `support` (landed by `previous`) towards `target` ahead whose three steps are valid and whose
  /// trail landing regular steps can leave (and `held` does not refuse: a landing the planner already holds); the
  /// lead landing nearest the target first. Checks only; each step check is counted in *step_checks.
  bool find(const Footstep& support, int previous, const Pose2D& target,
            const std::function<bool(const Footstep&)>& held, int64_t* step_checks, CrossingSteps* out);

 private:
  /// The actions of `candidates` that may follow `previous` from `from`, into `out` as (distance of their stance
  /// centre from `target`, action), nearest first; at most `keep` of them are left.
  void rankFollowers(const Footstep& from, int previous, const Pose2D& target, const std::vector<int>& candidates,
                     size_t keep, std::vector<std::pair<double, int>>* out) const;

  std::shared_ptr<const StepChecker> checker_;
  std::shared_ptr<const ActionTable> table_;
  const CrossingRules* rules_;                          ///< the checker's; null without a crossing family
  std::vector<std::pair<double, int>> leads_, trails_;  ///< find()'s scratch: (distance, action)
};

}  // namespace replan
