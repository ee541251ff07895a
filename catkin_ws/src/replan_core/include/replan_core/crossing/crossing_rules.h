/// @file
/// The crossing family's rules as the planner asks them (action_set.h: a prep, a lead and a trail step over a bar):
/// which actions belong to it, which own their lift-off, and which may follow which. The planner's step checker hands
/// these out (StepChecker::crossingRules()); a checker without a crossing family has none.
#pragma once

#include <memory>

#include "replan_core/action_set/action_set.h"

namespace replan {

class CrossingRules {
 public:
  virtual ~CrossingRules() = default;
  /// Is `action` one of the long crossing actions that the planner uses only where regular steps are blocked
  /// (PlannerParameters::crossing_step_cost, crossing_rank_penalty)? Real-time safe.
  virtual bool isCrossing(int action) const = 0;
  /// Does `action` carry its own lift-off (its check does not use the stance's StepChecker::checkLiftOff() half)?
  /// Such an action can leave a stance whose lift-off collides. Real-time safe.
  virtual bool ownsLiftOff(int action) const = 0;
  /// May `action` be taken right after `previous_action` at all (the family's pairing, independent of the world)?
  /// The step check refuses a pair that does not follow; the planner skips such pairs without checking them.
  /// Real-time safe.
  virtual bool follows(int previous_action, int action) const = 0;
};

/// The rules of an action set's crossing family: ActionKind, ActionSet::ownsLiftOff and ActionSet::canFollow; an
/// unknown action is no crossing, owns nothing and follows nothing.
class ActionSetCrossingRules : public CrossingRules {
 public:
  explicit ActionSetCrossingRules(std::shared_ptr<const ActionSet> actions) : actions_(std::move(actions)) {}
  bool isCrossing(int action) const override;
  bool ownsLiftOff(int action) const override;
  bool follows(int previous_action, int action) const override;

 private:
  std::shared_ptr<const ActionSet> actions_;
};

}  // namespace replan
