/// @file
/// The OMPL spaces of the footstep planner: state = support foot SE(2) pose + which foot supports (a compound of
/// SE2StateSpace and a two-valued DiscreteStateSpace), control = the action index (DiscreteControlSpace), and the
/// state propagator that lands the swing foot.
#pragma once

#include <ompl/base/spaces/DiscreteStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/spaces/DiscreteControlSpace.h>

#include <memory>

#include "replan_core/common/pose2d.h"
#include "replan_core/planner/step_checker.h"

namespace replan {

/// Support foot (side and pose) of an OMPL state of the footstep space.
Footstep stateToFootstep(const ompl::base::State* state);
/// Writes a support foot into an OMPL state of the footstep space (apex height is not part of the state).
void footstepToState(const Footstep& foot, ompl::base::State* state);
/// The action index held by an OMPL control of the footstep control space.
int controlToAction(const ompl::control::Control* control);
void actionToControl(int action, ompl::control::Control* control);

/// Lands the swing foot: the new support is the landing of the action from the current support.
class FootstepPropagator : public ompl::control::StatePropagator {
 public:
  FootstepPropagator(const ompl::control::SpaceInformationPtr& si, std::shared_ptr<const StepChecker> checker);
  void propagate(const ompl::base::State* state, const ompl::control::Control* control, double duration,
                 ompl::base::State* result) const override;

 private:
  std::shared_ptr<const StepChecker> checker_;
};

/// Builds the space information: SE(2) bounded by `bounds`, sides {0: left, 1: right}, one control step per action.
/// The state validity checker tests that the support sole lies in the bounds; step validity (swept volume, placement)
/// depends on the action and is checked by the directed control sampler.
ompl::control::SpaceInformationPtr makeFootstepSpaceInformation(std::shared_ptr<const StepChecker> checker,
                                                                const Eigen::AlignedBox2d& bounds);

}  // namespace replan
