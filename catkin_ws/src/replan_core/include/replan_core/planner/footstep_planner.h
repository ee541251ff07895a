/// @file
/// RRT footstep planner over the dense action set (OMPL control-based planning, after Baudouin et al. 2011).
///
/// The OMPL state is the support foot's SE(2) pose plus which foot supports, the control is the action index.
/// A goal-biased RRT extends its tree with a directed control sampler that ranks every action towards the sampled
/// stance and keeps the best collision-free one. Within its budget it keeps improving (branch-and-bound restarts
/// towards fewer steps and a shorter path) and returns the best plan when the termination condition fires. The last
/// step always brings the feet parallel, side by side, at the goal.
#pragma once

#include <ompl/base/PlannerTerminationCondition.h>

#include <memory>
#include <string>
#include <vector>

#include "replan_core/common/pose2d.h"
#include "replan_core/planner/phase_profile.h"
#include "replan_core/planner/planner_parameters.h"
#include "replan_core/planner/step_checker.h"

namespace replan {

enum class PlanStatus {
  kSolved,
  kTimeout,         ///< no plan within the budget (the goal may still be reachable)
  kInvalidInput,    ///< NaN or inf in the start or goal, or a bad tolerance
  kStartInvalid,    ///< the start stance is not valid (in collision, off the floor, in a floor zone)
  kGoalOutsideMap,  ///< the goal stance lies outside the map
  kGoalInvalid,     ///< the goal stance is in collision or in a floor zone
  kAlreadyAtGoal,   ///< the start stance is within tolerance of the goal: nothing to do
};
const char* toString(PlanStatus s);

/// One planned step: the foot that lands and the action that produced it.
struct PlannedStep {
  Footstep foot;
  int action = -1;
};

struct PlanRequest {
  Footstep left;   ///< current stance, left sole (side must be kLeft)
  Footstep right;  ///< current stance, right sole
  /// The foot that swings first; kAny lets the planner choose (from standing). When replanning mid-walk the swing foot
  /// is fixed by the committed steps.
  enum class FirstSwing { kAny, kLeft, kRight } first_swing = FirstSwing::kAny;
  /// With a fixed first swing: the action that landed the support foot (the previous action of the first step's
  /// swept volume); -1 derives it from the stance.
  int support_action = -1;
  Pose2D goal;  ///< feet centre
  double tolerance_xy = 0.10;
  double tolerance_yaw = 0.15;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kTimeout;
  std::string message;
  std::vector<PlannedStep> steps;   ///< the steps to take in order; the last one closes the stance at the goal
  double planning_time_ms = 0.0;    ///< the whole query
  double first_solution_ms = -1.0;  ///< time to the first solution, -1 if none
  double best_solution_ms = -1.0;   ///< time at which the returned plan was found
  double path_length = 0.0;         ///< m, length of the feet-centre path
  double cost = 0.0;
  int64_t iterations = 0;
  int64_t step_checks = 0;
  int solutions = 0;  ///< improving solutions found
  int restarts = 0;
  size_t tree_size = 0;
  PhaseSeconds phase_cpu_s{};  ///< thread CPU time of the query by phase (PhaseProfile); the field's build included
  int64_t dead_ends = 0;       ///< landings dropped because no step could leave them (FootstepRrtStats::dead_ends)
  StepValidity start_check;    ///< why the start was rejected (kStartInvalid)
  StepValidity goal_check;     ///< why the goal was rejected (kGoalInvalid, kGoalOutsideMap)
};

/// Checks a request before planning: finite poses, sane tolerances, goal inside the map and valid, start valid, not
/// already at the goal. Returns false with `result->status` and `message` set when there is nothing to plan.
bool screenRequest(const StepChecker& checker, const PlanRequest& request, PlanResult* result);

/// A root of the search: the support foot, the other foot, and the action that left them so.
struct PlanStart {
  Footstep support;
  Footstep other;
  int previous_action = -1;
};
/// The roots a request allows (both feet from standing; one when the first swing is fixed).
std::vector<PlanStart> planStarts(const StepChecker& checker, const PlanRequest& request);

/// Feet-centre path length of a stance followed by steps (m): the polyline through the midpoints of consecutive soles.
double footstepPathLength(const Footstep& left, const Footstep& right, const std::vector<PlannedStep>& steps);

class CostToGo;
/// The cost-to-go field of a query (planner/cost_to_go.h) over the start and goal grown by params.field_margin,
/// from the checker's fieldRaster(); null when unguided or the checker has no map to show.
std::shared_ptr<const CostToGo> buildCostToGo(const StepChecker& checker, const PlannerParameters& params,
                                              const Pose2D& start, const Pose2D& goal);

class FootstepPlanner {
 public:
  FootstepPlanner(std::shared_ptr<const StepChecker> checker, const PlannerParameters& params);
  ~FootstepPlanner();

  const PlannerParameters& parameters() const { return params_; }
  void setParameters(const PlannerParameters& params) { params_ = params; }
  const StepChecker& checker() const { return *checker_; }

  /// Plans within the parameters' budget.
  PlanResult plan(const PlanRequest& request) const;
  /// Plans until `ptc` fires (or the parameters' budget and improvement time run out, whichever comes first).
  PlanResult plan(const PlanRequest& request, const ompl::base::PlannerTerminationCondition& ptc) const;

 private:
  std::shared_ptr<const StepChecker> checker_;
  std::shared_ptr<const class ActionTable> table_;
  PlannerParameters params_;
};

/// Centre between two soles (the feet centre), with the mean heading.
Pose2D feetCentre(const Footstep& a, const Footstep& b);
/// The stance of parallel feet around `centre` at `separation`.
void stanceAround(const Pose2D& centre, double separation, Footstep* left, Footstep* right);

}  // namespace replan
