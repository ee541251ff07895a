#include "replan_core/planner/footstep_planner.h"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/util/Console.h>
#include <ompl/util/Time.h>

#include <cmath>
#include <sstream>

#include "replan_core/common/logger.h"
#include "replan_core/planner/action_table.h"
#include "replan_core/planner/cost_to_go.h"
#include "replan_core/planner/footstep_goal.h"
#include "replan_core/planner/footstep_rrt.h"
#include "replan_core/planner/footstep_state_space.h"

namespace replan {

namespace ob = ompl::base;

namespace {
const Logger kLog("replan.planner");
// A standing stance counts as "feet together" when each sole is this close to the parallel stance.
constexpr double kStanceTolerance = 0.02;     // m
constexpr double kStanceYawTolerance = 0.05;  // rad

bool soleInside(const Eigen::AlignedBox2d& box, const Footstep& f) { return box.contains(f.pose.position()); }
}  // namespace

const char* toString(StepStatus s) {
  switch (s) {
    case StepStatus::kValid:
      return "valid";
    case StepStatus::kCollision:
      return "collision";
    case StepStatus::kFloorZone:
      return "floor zone";
    case StepStatus::kOffFloor:
      return "off the floor";
    case StepStatus::kUnreachable:
      return "unreachable";
    case StepStatus::kNonFinite:
      return "non-finite pose";
    case StepStatus::kMovingObstacle:
      return "in the way of a moving obstacle";
  }
  return "?";
}

const char* toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::kSolved:
      return "solved";
    case PlanStatus::kTimeout:
      return "no plan within the time budget";
    case PlanStatus::kInvalidInput:
      return "invalid input";
    case PlanStatus::kStartInvalid:
      return "start stance invalid";
    case PlanStatus::kGoalOutsideMap:
      return "goal outside the map";
    case PlanStatus::kGoalInvalid:
      return "goal stance invalid";
    case PlanStatus::kAlreadyAtGoal:
      return "already at the goal";
  }
  return "?";
}

const ParameterTable<PlannerParameters>& PlannerParameters::parameterTable() {
  using P = PlannerParameters;
  using R = ParameterRange;
  static const ParameterTable<P> table = {
      {"time_budget", &P::time_budget, R::closed(0.01, 60.0), "s", "hard limit of one query"},
      {"improvement_time", &P::improvement_time, R::closed(0.0, 60.0), "s",
       "spent improving after the first solution (0: return the first solution)"},
      {"max_iterations", &P::max_iterations, R::atLeast(0), "", "tree extensions per query (0: unlimited)"},
      {"goal_bias", &P::goal_bias, R::closed(0.0, 1.0), "", "probability of extending towards the goal"},
      {"yaw_weight", &P::yaw_weight, R::closed(0.0, 10.0), "m/rad", "in the distance between stances"},
      {"checks_per_extension", &P::checks_per_extension, R::closed(1, 10000), "",
       "best-ranked actions checked before an extension gives up"},
      {"length_weight", &P::length_weight, R::closed(0.0, 100.0), "per m",
       "plan cost = steps + length_weight * path length"},
      {"min_improvement", &P::min_improvement, R::openClosed(0.0, 1.0), "",
       "an anytime solution must cost less than this times the best so far"},
      {"sampling_margin", &P::sampling_margin, R::closed(0.0, 100.0), "m",
       "around the start and goal, added to the local sampling box"},
      {"global_sampling", &P::global_sampling, R::closed(0.0, 1.0), "",
       "probability of sampling the whole floor instead of the local box"},
      {"duplicate_distance", &P::duplicate_distance, R::closed(0.0, 0.5), "m",
       "a new stance this close to a known one is dropped"},
      {"dynamic_domain", &P::dynamic_domain, R::closed(0.0, 100.0), "m",
       "targets farther from a stance whose extension failed are skipped (0: off)"},
      {"crossing_step_cost", &P::crossing_step_cost, R::closed(0.0, 100.0), "",
       "added to the cost 1 of a crossing action"},
      {"crossing_rank_penalty", &P::crossing_rank_penalty, R::closed(0.0, 10.0), "m",
       "added to a crossing action's ranking distance in the directed sampler"},
      {"guided", &P::guided, R::closed(0, 1), "", "guide the search with a cost-to-go field over the map"},
      {"field_cell", &P::field_cell, R::closed(0.02, 1.0), "m", "cell of the cost-to-go grid"},
      {"field_margin", &P::field_margin, R::closed(0.0, 100.0), "m",
       "around the start and goal covered by the cost-to-go field"},
      {"guide_lookahead", &P::guide_lookahead, R::closed(0.05, 10.0), "m",
       "down the field to the target of a goal-directed step"},
      {"field_min_clearance", &P::field_min_clearance, R::closed(0.0, 10.0), "feet separations",
       "stance centres nearer to a tall obstacle or a zone cost 50 per m in the field"},
      {"field_body_clearance", &P::field_body_clearance, R::closed(0.0, 10.0), "feet separations",
       "from a tall obstacle beyond which the field costs 1 per m"},
      {"seed", &P::seed, R::closed(0, 1 << 30), "", "RNG seed: the same seed and limits give the same plan"},
  };
  return table;
}

bool PlannerParameters::validate(std::string* error) const {
  return validateTable(parameterTable(), *this, "planner", error);
}

Pose2D feetCentre(const Footstep& a, const Footstep& b) {
  return Pose2D(0.5 * (a.pose.x + b.pose.x), 0.5 * (a.pose.y + b.pose.y),
                wrapAngle(a.pose.yaw + 0.5 * wrapAngle(b.pose.yaw - a.pose.yaw)));
}

void stanceAround(const Pose2D& centre, double separation, Footstep* left, Footstep* right) {
  left->side = Side::kLeft;
  left->pose = centre.compose(Pose2D(0.0, 0.5 * separation, 0.0));
  right->side = Side::kRight;
  right->pose = centre.compose(Pose2D(0.0, -0.5 * separation, 0.0));
}

double footstepPathLength(const Footstep& left, const Footstep& right, const std::vector<PlannedStep>& steps) {
  if (steps.empty()) return 0.0;
  // The sole sequence: the foot that stays first, then every landing.
  Footstep prev = steps.front().foot.side == Side::kLeft ? right : left;
  Footstep swing = steps.front().foot.side == Side::kLeft ? left : right;
  Pose2D mid = feetCentre(prev, swing);
  double length = 0.0;
  for (const PlannedStep& s : steps) {
    const Pose2D m = feetCentre(prev, s.foot);
    length += std::hypot(m.x - mid.x, m.y - mid.y);
    mid = m;
    prev = s.foot;
  }
  return length;
}

FootstepPlanner::FootstepPlanner(std::shared_ptr<const StepChecker> checker, const PlannerParameters& params)
    : checker_(std::move(checker)),
      table_(std::make_shared<ActionTable>(*checker_, checker_->feetSeparation(), params.crossing_step_cost)),
      params_(params) {
  // OMPL's console output would go around our logger; the planner reports through PlanResult instead.
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
}

FootstepPlanner::~FootstepPlanner() = default;

PlanResult FootstepPlanner::plan(const PlanRequest& request) const {
  return plan(request, ob::PlannerTerminationCondition([] { return false; }));
}

bool screenRequest(const StepChecker& checker, const PlanRequest& request, PlanResult* result) {
  auto reject = [](PlanResult* r, PlanStatus status, const std::string& message) {
    r->status = status;
    r->message = message;
    return false;
  };
  if (!request.left.pose.isFinite() || !request.right.pose.isFinite() || !request.goal.isFinite()) {
    return reject(result, PlanStatus::kInvalidInput, "non-finite start or goal pose");
  }
  if (request.left.side != Side::kLeft || request.right.side != Side::kRight) {
    return reject(result, PlanStatus::kInvalidInput, "start stance: left and right soles swapped");
  }
  if (!(request.tolerance_xy > 0.0) || !(request.tolerance_yaw > 0.0) || !std::isfinite(request.tolerance_xy) ||
      !std::isfinite(request.tolerance_yaw)) {
    return reject(result, PlanStatus::kInvalidInput, "goal tolerance must be positive and finite");
  }
  if (checker.actionCount() == 0) return reject(result, PlanStatus::kInvalidInput, "empty action set");
  const double sep = checker.feetSeparation();
  const Eigen::AlignedBox2d floor = checker.floorBounds();

  Footstep goal_left, goal_right;
  stanceAround(request.goal, sep, &goal_left, &goal_right);
  if (!soleInside(floor, goal_left) || !soleInside(floor, goal_right)) {
    result->goal_check.status = StepStatus::kOffFloor;
    return reject(result, PlanStatus::kGoalOutsideMap, "goal stance outside the map");
  }
  result->goal_check = checker.checkStance(goal_left, goal_right);
  if (!result->goal_check.valid()) {
    return reject(result, PlanStatus::kGoalInvalid, std::string("goal stance: ") + toString(result->goal_check.status));
  }
  result->start_check = checker.checkStance(request.left, request.right);
  if (!result->start_check.valid()) {
    return reject(result, PlanStatus::kStartInvalid,
                  std::string("start stance: ") + toString(result->start_check.status));
  }
  const Pose2D start_centre = feetCentre(request.left, request.right);
  Footstep parallel_left, parallel_right;
  stanceAround(start_centre, sep, &parallel_left, &parallel_right);
  const bool parallel = std::hypot(parallel_left.pose.x - request.left.pose.x,
                                   parallel_left.pose.y - request.left.pose.y) < kStanceTolerance &&
                        std::abs(wrapAngle(request.left.pose.yaw - request.right.pose.yaw)) < kStanceYawTolerance;
  if (parallel && request.first_swing == PlanRequest::FirstSwing::kAny &&
      std::hypot(start_centre.x - request.goal.x, start_centre.y - request.goal.y) <= request.tolerance_xy &&
      std::abs(wrapAngle(start_centre.yaw - request.goal.yaw)) <= request.tolerance_yaw) {
    return reject(result, PlanStatus::kAlreadyAtGoal, "start stance within the goal tolerance");
  }

  return true;
}

std::vector<PlanStart> planStarts(const StepChecker& checker, const PlanRequest& request) {
  std::vector<PlanStart> starts;
  auto add = [&](const Footstep& support, const Footstep& other) {
    const bool given = request.first_swing != PlanRequest::FirstSwing::kAny && request.support_action >= 0 &&
                       request.support_action < checker.actionCount();
    starts.push_back({support, other, given ? request.support_action : checker.stanceAction(support, other)});
  };
  // The support foot is the one that does not swing first.
  if (request.first_swing != PlanRequest::FirstSwing::kLeft) add(request.left, request.right);
  if (request.first_swing != PlanRequest::FirstSwing::kRight) add(request.right, request.left);
  return starts;
}

std::shared_ptr<const CostToGo> buildCostToGo(const StepChecker& checker, const PlannerParameters& params,
                                              const Pose2D& start, const Pose2D& goal) {
  if (!params.guided) return nullptr;
  Eigen::AlignedBox2d box;
  box.extend(start.position());
  box.extend(goal.position());
  box.min().array() -= params.field_margin;
  box.max().array() += params.field_margin;
  box = box.intersection(checker.floorBounds());
  if (box.isEmpty()) return nullptr;
  FieldRaster raster;
  raster.resize(box, params.field_cell);
  if (!checker.fieldRaster(&raster)) return nullptr;
  CostToGoOptions options;
  const double sep = checker.feetSeparation();
  options.min_clearance = options.zone_clearance = params.field_min_clearance * sep;
  options.body_clearance = std::max(options.min_clearance, params.field_body_clearance * sep);
  auto field = std::make_shared<CostToGo>(options);
  field->build(raster, goal.position());
  return field;
}

PlanResult FootstepPlanner::plan(const PlanRequest& request, const ob::PlannerTerminationCondition& ptc) const {
  const auto t0 = ompl::time::now();
  PlanResult result;
  auto finish = [&](PlanStatus status, const std::string& message) {
    result.status = status;
    result.message = message;
    result.planning_time_ms = 1e3 * ompl::time::seconds(ompl::time::now() - t0);
    return result;
  };
  if (!screenRequest(*checker_, request, &result)) return finish(result.status, result.message);
  const double sep = checker_->feetSeparation();
  const Eigen::AlignedBox2d floor = checker_->floorBounds();
  const Pose2D start_centre = feetCentre(request.left, request.right);

  Eigen::AlignedBox2d box;
  box.extend(start_centre.position());
  box.extend(request.goal.position());
  box.min().array() -= params_.sampling_margin;
  box.max().array() += params_.sampling_margin;
  box = box.intersection(floor);

  auto si = makeFootstepSpaceInformation(checker_, floor);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  std::vector<Footstep> others;
  std::vector<int> root_actions;
  for (const PlanStart& st : planStarts(*checker_, request)) {
    ob::State* state = si->allocState();
    footstepToState(st.support, state);
    pdef->addStartState(state);
    si->freeState(state);
    others.push_back(st.other);
    root_actions.push_back(st.previous_action);
  }
  pdef->setGoal(std::make_shared<FootstepGoal>(si, request.goal, request.tolerance_xy, request.tolerance_yaw, sep));

  // The field's build counts in the query's budget (the replanner's reaction budget is short).
  const auto budget = ob::timedPlannerTerminationCondition(params_.time_budget);
  PhaseProfile field_profile;
  field_profile.start();
  field_profile.switchTo(PlannerPhase::kField);
  const std::shared_ptr<const CostToGo> field = buildCostToGo(*checker_, params_, start_centre, request.goal);
  field_profile.switchTo(PlannerPhase::kOther);
  FootstepRrt rrt(si, checker_, table_, params_, box, floor, others, root_actions, field);
  rrt.setProblemDefinition(pdef);
  rrt.setup();
  const ob::PlannerStatus status = rrt.solve(ob::plannerOrTerminationCondition(ptc, budget));
  const FootstepRrtStats& st = rrt.stats();
  result.iterations = st.iterations;
  result.step_checks = st.step_checks;
  result.solutions = st.solutions;
  result.restarts = st.restarts;
  result.tree_size = st.tree_size;
  result.dead_ends = st.dead_ends;
  result.phase_cpu_s = st.phase_cpu_s;
  result.phase_cpu_s[static_cast<size_t>(PlannerPhase::kField)] +=
      field_profile.seconds()[static_cast<size_t>(PlannerPhase::kField)];
  result.first_solution_ms = st.first_solution_s >= 0.0 ? 1e3 * st.first_solution_s : -1.0;
  result.best_solution_ms = st.best_solution_s >= 0.0 ? 1e3 * st.best_solution_s : -1.0;
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    return finish(PlanStatus::kTimeout, "no plan within the time budget");
  }
  for (const auto& s : rrt.bestSteps()) result.steps.push_back(PlannedStep{s.first, s.second});
  result.cost = st.best_cost;
  result.path_length = footstepPathLength(request.left, request.right, result.steps);
  return finish(PlanStatus::kSolved, "");
}

}  // namespace replan
