#include "replan_core/planner/escape_step.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "replan_core/crossing/crossing_rules.h"
#include "replan_core/planner/cost_to_go.h"
#include "replan_core/planner/plan_verification.h"

namespace replan {

EscapeStepFinder::EscapeStepFinder(std::shared_ptr<const StepChecker> checker,
                                   std::shared_ptr<const WalkingPatternGenerator> generator,
                                   std::shared_ptr<const RobotBodies> bodies, std::shared_ptr<const OccupancyMap> map,
                                   const EscapeStepParameters& params)
    : checker_(std::move(checker)),
      generator_(std::move(generator)),
      bodies_(std::move(bodies)),
      map_(std::move(map)),
      params_(params) {}

bool EscapeStepFinder::motionFree(const PlanRequest& request, const PlannedStep& step, std::string* hit_body) const {
  PlanVerification v;
  verifyMotion(*generator_, bodies_, *map_, request, {step}, params_.sample_period, &v);
  if (hit_body) *hit_body = v.motion_checked ? v.motion_hit_body : "gait: " + v.gait_error;
  return v.motion_checked && v.motion_free;
}

bool EscapeStepFinder::stillFree(const Footstep& left, const Footstep& right, const PlannedStep& step) const {
  PlanRequest request;
  request.left = left;
  request.right = right;
  return motionFree(request, step, nullptr);
}

EscapeStepResult EscapeStepFinder::find(const PlanRequest& request, const CostToGo* field,
                                        const ompl::base::PlannerTerminationCondition& ptc) const {
  const auto start = std::chrono::steady_clock::now();
  EscapeStepResult result;
  // Candidates: every regular step the placement rules allow from either foot, refused at most by the swept
  // volumes (a sole off the floor, in a zone or out of reach stays refused whatever the motion).
  struct Candidate {
    double rank;
    PlannedStep step;
  };
  std::vector<Candidate> candidates;
  const CrossingRules* rules = checker_->crossingRules();
  const bool guided = field && !field->empty();
  for (const PlanStart& root : planStarts(*checker_, request)) {
    for (int a = 0; a < checker_->actionCount(); ++a) {
      if (rules && rules->isCrossing(a)) continue;
      const StepValidity v = checker_->checkStep(root.support, root.previous_action, a);
      if (!v.valid() && v.status != StepStatus::kCollision) continue;
      const Footstep landing = checker_->landing(root.support, a);
      const Pose2D centre = feetCentre(root.support, landing);
      const double rank =
          guided ? field->value(centre.position()) : std::hypot(centre.x - request.goal.x, centre.y - request.goal.y);
      if (std::isfinite(rank)) candidates.push_back({rank, {landing, a}});
    }
  }
  result.candidates = static_cast<int>(candidates.size());
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& x, const Candidate& y) { return x.rank < y.rank; });
  for (const Candidate& c : candidates) {
    if (result.checked >= params_.max_candidates || ptc()) break;
    ++result.checked;
    if (motionFree(request, c.step, &result.hit_body)) {
      result.found = true;
      result.step = c.step;
      result.hit_body.clear();
      break;
    }
  }
  result.time_ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace replan
