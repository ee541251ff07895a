#include "replan_core/planner/footstep_state_space.h"

namespace replan {

namespace ob = ompl::base;
namespace oc = ompl::control;

Footstep stateToFootstep(const ob::State* state) {
  const auto* compound = state->as<ob::CompoundState>();
  const auto* se2 = compound->as<ob::SE2StateSpace::StateType>(0);
  const auto* side = compound->as<ob::DiscreteStateSpace::StateType>(1);
  Footstep f;
  f.side = side->value == 0 ? Side::kLeft : Side::kRight;
  f.pose = Pose2D(se2->getX(), se2->getY(), se2->getYaw());
  return f;
}

void footstepToState(const Footstep& foot, ob::State* state) {
  auto* compound = state->as<ob::CompoundState>();
  auto* se2 = compound->as<ob::SE2StateSpace::StateType>(0);
  se2->setXY(foot.pose.x, foot.pose.y);
  se2->setYaw(foot.pose.yaw);
  compound->as<ob::DiscreteStateSpace::StateType>(1)->value = static_cast<int>(foot.side);
}

int controlToAction(const oc::Control* control) { return control->as<oc::DiscreteControlSpace::ControlType>()->value; }

void actionToControl(int action, oc::Control* control) {
  control->as<oc::DiscreteControlSpace::ControlType>()->value = action;
}

FootstepPropagator::FootstepPropagator(const oc::SpaceInformationPtr& si, std::shared_ptr<const StepChecker> checker)
    : oc::StatePropagator(si), checker_(std::move(checker)) {}

void FootstepPropagator::propagate(const ob::State* state, const oc::Control* control, double /*duration*/,
                                   ob::State* result) const {
  footstepToState(checker_->landing(stateToFootstep(state), controlToAction(control)), result);
}

oc::SpaceInformationPtr makeFootstepSpaceInformation(std::shared_ptr<const StepChecker> checker,
                                                     const Eigen::AlignedBox2d& bounds) {
  auto se2 = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds b(2);
  b.setLow(0, bounds.min().x());
  b.setLow(1, bounds.min().y());
  b.setHigh(0, bounds.max().x());
  b.setHigh(1, bounds.max().y());
  se2->setBounds(b);
  auto side = std::make_shared<ob::DiscreteStateSpace>(0, 1);
  auto space = std::make_shared<ob::CompoundStateSpace>();
  space->addSubspace(se2, 1.0);
  space->addSubspace(side, 0.0);
  space->lock();

  auto controls = std::make_shared<oc::DiscreteControlSpace>(space, 0, checker->actionCount() - 1);
  auto si = std::make_shared<oc::SpaceInformation>(space, controls);
  si->setStatePropagator(std::make_shared<FootstepPropagator>(si, checker));
  // One control application is one footstep.
  si->setPropagationStepSize(1.0);
  si->setMinMaxControlDuration(1, 1);
  const Eigen::AlignedBox2d box = bounds;
  si->setStateValidityChecker([box](const ob::State* s) {
    const Footstep f = stateToFootstep(s);
    return f.pose.isFinite() && box.contains(f.pose.position());
  });
  si->setup();
  return si;
}

}  // namespace replan
