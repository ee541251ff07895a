#include "replan_core/crossing/crossing_rules.h"

namespace replan {

bool ActionSetCrossingRules::isCrossing(int action) const {
  return actions_->valid(action) && actions_->isCrossing(action);
}

bool ActionSetCrossingRules::ownsLiftOff(int action) const {
  return actions_->valid(action) && actions_->ownsLiftOff(action);
}

bool ActionSetCrossingRules::follows(int previous_action, int action) const {
  return actions_->valid(previous_action) && actions_->valid(action) && actions_->canFollow(previous_action, action);
}

}  // namespace replan
