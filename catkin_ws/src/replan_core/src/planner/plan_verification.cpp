#include "replan_core/planner/plan_verification.h"

#include "replan_core/swept_volume/sampled_motion_checker.h"

namespace replan {

void verifySteps(const StepChecker& checker, const PlanRequest& request, const std::vector<PlannedStep>& steps,
                 PlanVerification* out) {
  out->steps_valid = true;
  if (steps.empty()) return;
  Footstep support = steps.front().foot.side == Side::kLeft ? request.right : request.left;
  const Footstep& other = steps.front().foot.side == Side::kLeft ? request.left : request.right;
  int previous = request.first_swing != PlanRequest::FirstSwing::kAny && request.support_action >= 0
                     ? request.support_action
                     : checker.stanceAction(support, other);
  for (size_t i = 0; i < steps.size(); ++i) {
    const StepValidity v = checker.checkStep(support, previous, steps[i].action);
    if (!v.valid()) {
      out->steps_valid = false;
      out->first_invalid_step = static_cast<int>(i);
      out->first_invalid_status = v.status;
      return;
    }
    support = steps[i].foot;
    previous = steps[i].action;
  }
}

bool trajectoryCollides(const LowerBodyTrajectory& trajectory, std::shared_ptr<const RobotBodies> bodies,
                        const OccupancyMap& map, double double_support, size_t first_step, double period, double* t_hit,
                        std::string* body) {
  const SampledMotionChecker checker(std::move(bodies), map.fclTree());
  // Step by step: the per-body prefilter box then spans one step, not the whole walk.
  for (size_t i = first_step; i < trajectory.timing.size(); ++i) {
    double t0 = 0.0, t1 = 0.0;
    stepSpan(trajectory, i, double_support, &t0, &t1);
    if (checker.collides(trajectory, t0, t1, period, true, t_hit, body)) return true;
  }
  // The standing phases before the first and after the last step.
  const double end = trajectory.samples.size() * trajectory.dt;
  if (trajectory.timing.empty()) return checker.collides(trajectory, 0.0, end, period, true, t_hit, body);
  if (first_step == 0) {
    const double first = (trajectory.timing.front().swing_begin - trajectory.start_index) * trajectory.dt;
    if (checker.collides(trajectory, 0.0, first, period, true, t_hit, body)) return true;
  }
  double t0 = 0.0, t1 = 0.0;
  stepSpan(trajectory, trajectory.timing.size() - 1, double_support, &t0, &t1);
  return t1 < end && checker.collides(trajectory, t1, end, period, true, t_hit, body);
}

void verifyMotion(const WalkingPatternGenerator& generator, std::shared_ptr<const RobotBodies> bodies,
                  const OccupancyMap& map, const PlanRequest& request, const std::vector<PlannedStep>& steps,
                  double period, PlanVerification* out, LowerBodyTrajectory* trajectory) {
  out->motion_checked = false;
  out->motion_free = false;
  if (steps.empty()) return;
  WalkState initial = generator.standingState(feetCentre(request.left, request.right));
  initial.feet[0] = request.left.pose;
  initial.feet[1] = request.right.pose;
  std::vector<Footstep> footsteps;
  for (const PlannedStep& s : steps) footsteps.push_back(s.foot);
  LowerBodyTrajectory local;
  LowerBodyTrajectory* traj = trajectory ? trajectory : &local;
  out->gait_status = generator.generate(initial, footsteps, 0, traj, &out->gait_error);
  if (out->gait_status != GaitStatus::kOk) return;
  out->motion_checked = true;
  out->motion_free = !trajectoryCollides(*traj, std::move(bodies), map, generator.parameters().double_support, 0,
                                         period, &out->motion_hit_t, &out->motion_hit_body);
}

}  // namespace replan
