#include "replan_core/replanner/replanner.h"

#include <ompl/base/PlannerTerminationCondition.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "replan_core/common/logger.h"
#include "replan_core/crossing/crossing_rules.h"
#include "replan_core/planner/escape_step.h"

namespace replan {

namespace {
const Logger kLog("replan.replanner");
// Below this budget a query cannot find anything useful: treat it as no time left.
constexpr double kMinBudget = 0.005;  // s
// Extra steps walked when the gait refuses a walk cut at the horizon (see walkHorizon).
constexpr int kHorizonRetryExtra = 2;
// Feet closer than this to the parallel stance need no closing step (the gait's own rule for a stop).
constexpr double kSideBySide = 0.01;     // m
constexpr double kSideBySideYaw = 0.02;  // rad
// Landings nearest the planned one come first among the changed landings: m of distance per rad of heading (about a
// sole's half length per rad, so that a turn counts as much as the toe's travel).
constexpr double kLandingYawWeight = 0.12;  // m/rad
// A landing change checks at most this many candidate steps alone, and walks (splices) at most this many of those
// that pass: each splice costs a few milliseconds of the reaction.
constexpr int kLandingChecks = 64;
constexpr int kLandingSplices = 2;
// Earlier plans kept for the controller's chain (Replanner::earlier_): each starts later than the one before and the
// controller plays one at most per step window of the commit horizon, so a few suffice.
constexpr size_t kEarlierPlans = 8;

// The status text of a failed query (e.g. "goal stance invalid: ..." for an unreachable goal): one wording for the
// query from standing and the replan while walking.
std::string planFailure(const PlanResult& plan) {
  return std::string(toString(plan.status)) + (plan.message.empty() ? "" : ": " + plan.message);
}
constexpr const char* kOwnCheckCollides = "own check: a planned step collides; not sent";

// Adds "kind: why" to the changes the reaction could not make.
void addRefusal(StepChange kind, const std::string& why, ReplanOutcome* out) {
  out->refused += (out->refused.empty() ? "" : "; ") + std::string(toString(kind)) + ": " + why;
}

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

const char* toString(ReplannerState s) {
  switch (s) {
    case ReplannerState::kIdle:
      return "idle";
    case ReplannerState::kPlanning:
      return "planning";
    case ReplannerState::kExecuting:
      return "executing";
    case ReplannerState::kStopping:
      return "stopping";
    case ReplannerState::kGoalReached:
      return "goal reached";
    case ReplannerState::kFailed:
      return "failed";
  }
  return "?";
}

const char* toString(StepChange c) {
  switch (c) {
    case StepChange::kNone:
      return "no change";
    case StepChange::kWayOn:
      return "new way on";
    case StepChange::kShorterLanding:
      return "shorter landing";
    case StepChange::kTurnedLanding:
      return "turned landing";
    case StepChange::kStop:
      return "stop with the feet together";
    case StepChange::kStepBack:
      return "step back";
  }
  return "?";
}

const ParameterTable<ReplannerParameters>& ReplannerParameters::parameterTable() {
  using P = ReplannerParameters;
  using R = ParameterRange;
  static const ParameterTable<P> table = {
      {"committed_steps", &P::committed_steps, R::closed(1, 10), "", "the step being executed and the next ones"},
      {"shorter_plan_ratio", &P::shorter_plan_ratio, R::closed(0.01, 1.0), "",
       "take a new plan when its remaining cost is at most this times the current one"},
      {"server_margin", &P::server_margin, R::closed(0.0, 2.0), "s",
       "between the emission of a trajectory and its first sample (k0)"},
      {"generation_reserve", &P::generation_reserve, R::closed(0.0, 1.0), "s",
       "kept from the budget for splicing, checking and sending"},
      {"max_budget", &P::max_budget, R::closed(0.01, 60.0), "s", "planning budget cap (also from standing)"},
      {"improvement_budget", &P::improvement_budget, R::closed(0.0, 10.0), "s",
       "budget of a search for a shorter plan while the current one is valid"},
      {"improvement_period", &P::improvement_period, R::closed(0.1, 600.0), "s",
       "between two searches for a shorter plan"},
      {"horizon_steps", &P::horizon_steps, R::closed(0, 1000), "",
       "uncommitted plan steps one generated trajectory walks (0: the whole plan)"},
      {"extend_below", &P::extend_below, R::closed(1, 100), "",
       "pending steps are spliced on below this many uncommitted steps (at most horizon_steps)"},
      {"replan_horizon_steps", &P::replan_horizon_steps, R::closed(0, 1000), "",
       "uncommitted steps the trajectory of a replan walks (0: horizon_steps; at most horizon_steps)"},
      {"reaction_budget", &P::reaction_budget, R::closed(0.0, 10.0), "s",
       "first query once a step became invalid; then a stop and the search goes on (0: the whole budget)"},
      {"goal_allowance_xy", &P::goal_allowance_xy, R::closed(0.0, 0.5), "m",
       "kept from the goal tolerance when planning (at most half of it)"},
      {"goal_allowance_yaw", &P::goal_allowance_yaw, R::closed(0.0, 0.5), "rad",
       "kept from the goal tolerance when planning (at most half of it)"},
      {"reanchor_xy", &P::reanchor_xy, R::closed(1e-3, 1.0), "m",
       "a measured feet centre off the model's by more re-anchors planning from rest"},
      {"reanchor_yaw", &P::reanchor_yaw, R::closed(1e-3, 1.0), "rad", "the same for the heading"},
      {"reanchor_max_xy", &P::reanchor_max_xy, R::closed(1e-3, 10.0), "m",
       "a measured stance farther off is not believed (at least reanchor_xy)"},
      {"reanchor_max_feet_mismatch", &P::reanchor_max_feet_mismatch, R::closed(1e-3, 0.5), "m",
       "measured feet that disagree more with the model's placement of one foot to the other are not used"},
      {"max_search_preemption", &P::max_search_preemption, R::closed(0.0, 60.0), "s",
       "searches preempted this long in a row: the next runs to its end (0: never preempted)"},
      {"escape_budget", &P::escape_budget, R::closed(0.0, 60.0), "s",
       "search for an escape step when no first step leaves the stance at rest (0: no escape steps)"},
  };
  return table;
}

bool ReplannerParameters::validate(std::string* error) const {
  if (!validateTable(parameterTable(), *this, "replanner", error)) return false;
  std::ostringstream e;
  if (horizon_steps > 0 && extend_below > horizon_steps)
    e << "extend_below " << extend_below << " above horizon_steps " << horizon_steps;
  else if (horizon_steps > 0 && replan_horizon_steps > horizon_steps)
    e << "replan_horizon_steps " << replan_horizon_steps << " above horizon_steps " << horizon_steps;
  else if (reanchor_max_xy < reanchor_xy)
    e << "reanchor_max_xy " << reanchor_max_xy << " below reanchor_xy " << reanchor_xy;
  if (e.tellp() == 0) return true;
  if (error) *error = "replanner parameter " + e.str();
  return false;
}

Replanner::Replanner(std::shared_ptr<const StepChecker> checker,
                     std::shared_ptr<const WalkingPatternGenerator> generator, const PlannerParameters& planner_params,
                     const ReplannerParameters& params, Clock clock)
    : checker_(std::move(checker)),
      generator_(std::move(generator)),
      planner_params_(planner_params),
      params_(params),
      clock_(clock ? std::move(clock) : Clock(steadySeconds)) {
  stanceAround(Pose2D(), checker_->feetSeparation(), &stance_left_, &stance_right_);
}

void Replanner::setStance(const Footstep& left, const Footstep& right) {
  stance_left_ = left;
  stance_right_ = right;
  current_.reset();
  earlier_.clear();
  accepted_.reset();
}

void Replanner::setMeasuredStance(const Footstep& left, const Footstep& right) {
  measured_ = MeasuredFeet{left, right};
  measured_->left.side = Side::kLeft;
  measured_->right.side = Side::kRight;
}

bool Replanner::goalReachedFrom(const Footstep& left, const Footstep& right) const {
  const Pose2D c = feetCentre(left, right);
  return std::hypot(c.x - goal_->x, c.y - goal_->y) <= tolerance_xy_ &&
         std::abs(wrapAngle(c.yaw - goal_->yaw)) <= tolerance_yaw_;
}

bool Replanner::reanchor(ReplanOutcome* out) {
  if (!measured_) return false;
  const StanceOffset o = stanceOffset(stance_left_, stance_right_, measured_->left, measured_->right);
  // A drift below the threshold still counts when it carries a stance planned near the goal tolerance's edge out of
  // it: the goal is judged from where the robot stands.
  const bool misses_goal =
      goal_ && goalReachedFrom(stance_left_, stance_right_) && !goalReachedFrom(measured_->left, measured_->right);
  const bool below = o.xy <= params_.reanchor_xy && o.yaw <= params_.reanchor_yaw;
  if (below && !misses_goal) return false;
  std::ostringstream os;
  os << std::fixed << std::setprecision(1) << "measured stance " << 100.0 * o.xy << " cm / " << std::setprecision(3)
     << o.yaw << " rad off the plan's";
  if (o.xy > params_.reanchor_max_xy || o.feet_mismatch > params_.reanchor_max_feet_mismatch) {
    ++measurements_refused_;
    os << std::setprecision(1) << " with the feet " << 100.0 * o.feet_mismatch
       << " cm off the planned placement: not believed, planning from the model";
    out->message = os.str();
    return false;
  }
  Footstep l, r;
  reanchoredStance(stance_left_, stance_right_, measured_->left, measured_->right, &l, &r);
  stance_left_ = l;
  stance_right_ = r;
  ++reanchors_;
  out->reanchored = true;
  out->reason = "re-anchored at rest: " + os.str() + (below ? ", out of the goal tolerance" : "");
  kLog.info("%s", out->reason.c_str());
  return true;
}

void Replanner::setGoal(const Pose2D& goal, double tolerance_xy, double tolerance_yaw) {
  goal_ = goal;
  tolerance_xy_ = tolerance_xy;
  tolerance_yaw_ = tolerance_yaw;
  plan_goal_anew_ = true;
}

void Replanner::plannedTolerance(PlanRequest* request) const {
  request->tolerance_xy = tolerance_xy_ - std::min(params_.goal_allowance_xy, 0.5 * tolerance_xy_);
  request->tolerance_yaw = tolerance_yaw_ - std::min(params_.goal_allowance_yaw, 0.5 * tolerance_yaw_);
}

PlannerParameters Replanner::queryParameters(double budget, ReplanOutcome* out) const {
  PlannerParameters pp = planner_params_;
  pp.time_budget = budget;
  constexpr uint64_t kSeeds = uint64_t{1} << 30;  // PlannerParameters' seed range
  pp.seed = static_cast<uint32_t>((uint64_t{planner_params_.seed} + replans_) % kSeeds);
  out->plan_seed = pp.seed;
  return pp;
}

void Replanner::clearGoal() {
  goal_.reset();
  plan_goal_anew_ = true;
}

const std::vector<int>& Replanner::actions() const {
  static const std::vector<int> kNone;
  return current_ ? current_->actions : kNone;
}

const std::vector<PlannedStep>& Replanner::pending() const {
  static const std::vector<PlannedStep> kNone;
  return current_ ? current_->pending : kNone;
}

int Replanner::stepInProgress(int64_t k) const {
  if (!current_) return 0;
  const auto& timing = current_->trajectory.timing;
  int i = 0;
  while (i < static_cast<int>(timing.size()) && timing[i].swing_end <= k) ++i;
  return i;
}

int Replanner::firstUncommitted(int64_t k) const {
  if (!current_) return 0;
  return std::min(stepInProgress(k) + params_.committed_steps, static_cast<int>(current_->trajectory.timing.size()));
}

int Replanner::plannedStepCount() const {
  return current_ ? static_cast<int>(current_->trajectory.timing.size() + current_->pending.size()) : 0;
}

PlannedStep Replanner::plannedStep(int j) const {
  const int n = static_cast<int>(current_->trajectory.timing.size());
  if (j < n)
    return {current_->trajectory.footsteps[static_cast<size_t>(j) + 2], current_->actions[static_cast<size_t>(j)]};
  return current_->pending[static_cast<size_t>(j - n)];
}

Replanner::Stance Replanner::stanceBefore(int step) const {
  Stance s;
  const auto& f = current_->trajectory.footsteps;
  s.left = f[0];
  s.right = f[1];
  for (int j = 0; j < step; ++j) {
    const PlannedStep p = plannedStep(j);
    s.land(p);
  }
  return s;
}

PlanRequest Replanner::requestFrom(const Stance& s, bool fixed_swing) const {
  PlanRequest r;
  r.left = s.left;
  r.right = s.right;
  r.left.side = Side::kLeft;
  r.right.side = Side::kRight;
  if (fixed_swing && s.last_action >= 0) {
    r.first_swing = s.last_landed == Side::kLeft ? PlanRequest::FirstSwing::kRight : PlanRequest::FirstSwing::kLeft;
    r.support_action = s.last_action;
  }
  r.goal = *goal_;
  plannedTolerance(&r);
  return r;
}

int Replanner::firstInvalid(int first, StepValidity* validity, int end) const {
  const int n = end < 0 ? plannedStepCount() : std::min(end, plannedStepCount());
  if (first >= n) return -1;
  Stance s = stanceBefore(first);
  for (int j = first; j < n; ++j) {
    const PlannedStep p = plannedStep(j);
    const Footstep& support = p.foot.side == Side::kLeft ? s.right : s.left;
    const int previous = previousAction(s, support);
    const StepValidity v = cycle_clock_
                               ? checker_->checkStepAt(support, previous, p.action, cycle_clock_(liftOffCycle(j)))
                               : checker_->checkStep(support, previous, p.action);
    if (!v.valid()) {
      if (validity) *validity = v;
      return j;
    }
    s.land(p);
  }
  return -1;
}

void Replanner::noteCollision(int j, const StepValidity& v, int64_t k_now) {
  const double dt = generator_->parameters().dt;
  const int64_t after = std::isfinite(v.collision_after_s) ? std::lround(v.collision_after_s / dt) : 0;
  warnings_.found(plannedStep(j).foot, k_now, liftOffCycle(j) + after);
}

void Replanner::noteAnswer(const Footstep& landing, ReplanOutcome* out) {
  if (!out->emitted) return;
  const std::optional<int64_t> cycles = warnings_.answered(landing);
  if (!cycles) return;
  out->warning_time_s = static_cast<double>(*cycles) * generator_->parameters().dt;
  ++warning_time_samples_;
  std::ostringstream os;
  os << std::fixed << std::setprecision(2) << " (warning " << out->warning_time_s << " s)";
  out->reason += os.str();
}

int64_t Replanner::liftOffCycle(int j) const {
  const auto& timing = current_->trajectory.timing;
  const int n = static_cast<int>(timing.size());
  if (j < n) return timing[static_cast<size_t>(j)].swing_begin;
  const GaitParameters& g = generator_->parameters();
  const int64_t period = static_cast<int64_t>(std::lround((g.single_support + g.double_support) / g.dt));
  const int64_t last = n > 0 ? timing.back().swing_begin : current_->trajectory.start_index;
  return last + (j - n + 1) * period;
}

StepStatus Replanner::stepsStatus(const Stance& from, const std::vector<PlannedStep>& steps,
                                  const std::vector<int64_t>& lift_offs) const {
  const bool timed = cycle_clock_ && lift_offs.size() == steps.size();
  Stance s = from;
  for (size_t i = 0; i < steps.size(); ++i) {
    const PlannedStep& p = steps[i];
    const Footstep& support = p.foot.side == Side::kLeft ? s.right : s.left;
    const int previous = previousAction(s, support);
    if (p.action < 0) return StepStatus::kUnreachable;
    const StepValidity v = timed ? checker_->checkStepAt(support, previous, p.action, cycle_clock_(lift_offs[i]))
                                 : checker_->checkStep(support, previous, p.action);
    if (!v.valid()) return v.status;
    s.land(p);
  }
  return StepStatus::kValid;
}

double Replanner::remainingCost(int first) const {
  const int n = plannedStepCount();
  const Stance s = stanceBefore(first);
  std::vector<PlannedStep> rest;
  for (int j = first; j < n; ++j) rest.push_back(plannedStep(j));
  return (n - first) + planner_params_.length_weight * footstepPathLength(s.left, s.right, rest);
}

int Replanner::replanHorizon() const {
  return params_.replan_horizon_steps > 0 ? params_.replan_horizon_steps : params_.horizon_steps;
}

GaitStatus Replanner::walkHorizon(const std::vector<PlannedStep>& steps, int horizon, const GaitCall& gait,
                                  LowerBodyTrajectory* t, std::vector<int>* actions, std::vector<PlannedStep>* pending,
                                  std::string* error) const {
  const int all = static_cast<int>(steps.size());
  const int h = horizon > 0 ? std::min(horizon, all) : all;
  // A walk that ends at rest right after a sharp step can ask more of the joints than one walking on through it:
  // when the cut walk fails, cut later, and at last walk the whole plan.
  GaitStatus g = GaitStatus::kOk;
  int tried = -1;
  for (int count : {h, std::min(h + kHorizonRetryExtra, all), all}) {
    if (count == tried) continue;
    tried = count;
    std::vector<Footstep> feet;
    actions->clear();
    for (int j = 0; j < count; ++j) {
      feet.push_back(steps[static_cast<size_t>(j)].foot);
      actions->push_back(steps[static_cast<size_t>(j)].action);
    }
    g = gait(feet, t, error);
    if (g == GaitStatus::kOk) {
      pending->assign(steps.begin() + count, steps.end());
      return g;
    }
  }
  return g;
}

void Replanner::emit(LowerBodyTrajectory&& t, std::vector<int>&& actions, std::vector<PlannedStep>&& pending, bool stop,
                     ReplanOutcome* out) {
  if (current_) {
    // A plan spliced into an earlier one is current again under its own id: keep one copy of each.
    const uint32_t id = current_->id;
    earlier_.erase(std::remove_if(earlier_.begin(), earlier_.end(), [id](const EmittedPlan& p) { return p.id == id; }),
                   earlier_.end());
    earlier_.push_back(std::move(*current_));
  }
  // The new plan replaces every earlier one from its first sample: those starting there or later are never played.
  const int64_t start = t.start_index;
  earlier_.erase(std::remove_if(earlier_.begin(), earlier_.end(),
                                [start](const EmittedPlan& p) { return p.trajectory.start_index >= start; }),
                 earlier_.end());
  if (earlier_.size() > kEarlierPlans) earlier_.erase(earlier_.begin(), earlier_.end() - kEarlierPlans);
  current_ = EmittedPlan{std::move(t), std::move(actions), std::move(pending), ++last_id_, stop};
  out->emitted = true;
  out->stop = stop;
  out->id = last_id_;
}

void Replanner::recordQuery(const PlanResult& plan, ReplanOutcome* out) {
  out->replanned = true;
  ++replans_;
  out->plan_status = plan.status;
  out->planning_ms += plan.planning_time_ms;
  out->plan_iterations += plan.iterations;
  out->plan_step_checks += plan.step_checks;
}

void Replanner::accepted(uint32_t id) {
  if (current_ && id == current_->id) {
    accepted_ = current_;
  } else {
    for (const EmittedPlan& p : earlier_) {
      if (p.id != id) continue;
      accepted_ = p;
      accepted_->stop = false;  // an earlier plan accepted late counts as a walk, even a stop
    }
  }
}

void Replanner::rejected(uint32_t id) {
  if (id != last_id_) return;
  if (accepted_) {
    // The controller still plays the last accepted plan: make it ours again. Ids keep increasing.
    current_ = accepted_;
  } else {
    // Nothing of this walk was accepted: the robot still stands at the stance. Plan again from there.
    current_.reset();
  }
  earlier_.clear();
  plan_goal_anew_ = true;  // whatever we planned did not happen
}

void Replanner::changeOrKeep(int64_t k_now, double t0, int u, int invalid, const std::string& no_way_on,
                             ReplanOutcome* out) {
  if (invalid >= 0) addRefusal(StepChange::kWayOn, no_way_on, out);
  const int n = static_cast<int>(current_->trajectory.timing.size());
  if (u >= n || (current_->stop && (invalid < 0 || invalid >= n))) {
    // Nothing left to walk, or already stopping on valid steps: the current trajectory ends at rest by itself.
    // Steps beyond it are not walked.
    current_->pending.clear();
    state_ = ReplannerState::kStopping;
    return;
  }
  if (spliceStart(k_now, t0, u) > current_->trajectory.timing[u].swing_begin) {
    out->message += "; too late for a stop before step " + std::to_string(u);
    if (invalid >= 0) addRefusal(StepChange::kNone, "too late for any change before step " + std::to_string(u), out);
    state_ = ReplannerState::kStopping;
    return;
  }
  // The landing changes need the plan's steps up to the invalid one walked first: within the replan horizon.
  const int h = replanHorizon();
  const bool graded = invalid >= u && invalid < plannedStepCount() && (h <= 0 || invalid - u <= h);
  bool margins_refused = false;
  if (graded && changeLanding(k_now, t0, u, invalid, out)) return;
  if (changeStop(k_now, t0, u, invalid, false, &margins_refused, out)) return;
  if (graded && changeStepBack(k_now, t0, u, invalid, out)) return;
  // Refused only by where a moving obstacle may be: the stop still ends the walk before the invalid step the
  // current trajectory goes on to, so it is the better of the two (the prediction's margins refuse both).
  if (margins_refused && changeStop(k_now, t0, u, invalid, true, nullptr, out)) return;
  state_ = ReplannerState::kStopping;
}

bool Replanner::changeLanding(int64_t k_now, double t0, int u, int invalid, ReplanOutcome* out) {
  for (StepChange kind : {StepChange::kShorterLanding, StepChange::kTurnedLanding}) {
    if (tryLandings(k_now, t0, u, invalid, landingCandidates(invalid, kind), kind, out)) return true;
  }
  return false;
}

bool Replanner::changeStop(int64_t k_now, double t0, int u, int invalid, bool in_margins, bool* margins_refused,
                           ReplanOutcome* out) {
  // Walking the valid steps before the invalid one keeps the robot going (and leaves the search more time before
  // the stop's closing step must be sent); feet together right after the committed steps is the fallback.
  const int h = replanHorizon();
  int valid = invalid > u ? invalid - u : 0;
  if (h > 0) valid = std::min(valid, h);
  std::vector<int> keeps = {valid};
  if (valid > 0) keeps.push_back(0);
  std::string why;
  for (int keep : keeps) {
    std::vector<PlannedStep> steps;
    for (int j = u; j < u + keep; ++j) steps.push_back(plannedStep(j));
    if (spliceStop(k_now, t0, u, std::move(steps), StepChange::kStop, in_margins, &why, margins_refused, out))
      return true;
  }
  out->message += "; " + why;
  addRefusal(StepChange::kStop, (in_margins ? "in a moving obstacle's margins too: " : "") + why, out);
  return false;
}

bool Replanner::changeStepBack(int64_t k_now, double t0, int u, int invalid, ReplanOutcome* out) {
  return tryLandings(k_now, t0, u, invalid, landingCandidates(invalid, StepChange::kStepBack), StepChange::kStepBack,
                     out);
}

std::vector<int> Replanner::landingCandidates(int invalid, StepChange kind) const {
  const Stance s = stanceBefore(invalid);
  const PlannedStep planned = plannedStep(invalid);
  const Footstep& support = planned.foot.side == Side::kLeft ? s.right : s.left;
  const double sign = sideSign(planned.foot.side), separation = checker_->feetSeparation();
  // In the support foot's frame, the swing side's lateral offset positive, as the action set describes a landing.
  auto relative = [&](const Footstep& f) {
    const Pose2D r = support.pose.relative(f.pose);
    return Pose2D(r.x, sign * r.y, sign * r.yaw);
  };
  const Pose2D want = relative(planned.foot);
  const CrossingRules* rules = checker_->crossingRules();
  std::vector<std::pair<double, int>> ranked;
  for (int a = 0; a < checker_->actionCount(); ++a) {
    if (a == planned.action || (rules && rules->isCrossing(a))) continue;
    const Pose2D r = relative(checker_->landing(support, a));
    const double dyaw = std::abs(wrapAngle(r.yaw - want.yaw));
    // Beside the stance foot is the stop's landing, not a change of the step.
    if (std::abs(r.x) <= kSideBySide && std::abs(r.y - separation) <= kSideBySide && std::abs(r.yaw) <= kSideBySideYaw)
      continue;
    bool fits = false;
    if (kind == StepChange::kShorterLanding) {
      fits = r.x > kSideBySide && r.x < want.x - kSideBySide;
    } else if (kind == StepChange::kTurnedLanding) {
      fits = std::abs(r.x - want.x) <= kSideBySide && (dyaw > kSideBySideYaw || std::abs(r.y - want.y) > kSideBySide);
    } else if (kind == StepChange::kStepBack) {
      fits = r.x < -kSideBySide;
    }
    // The planned apex first among the actions landing on one pose (a tie-break, well under a grid cell).
    const double apex = std::abs(checker_->landing(support, a).apex_height - planned.foot.apex_height);
    if (fits) ranked.emplace_back(std::hypot(r.x - want.x, r.y - want.y) + kLandingYawWeight * dyaw + 1e-3 * apex, a);
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  // One action per landing pose: its other apexes land on the same spot, and the checks are better spent elsewhere.
  std::vector<int> actions;
  std::vector<Pose2D> poses;
  for (const auto& r : ranked) {
    const Pose2D p = checker_->landing(support, r.second).pose;
    const bool seen = std::any_of(poses.begin(), poses.end(), [&](const Pose2D& q) {
      return std::hypot(p.x - q.x, p.y - q.y) < 1e-6 && std::abs(wrapAngle(p.yaw - q.yaw)) < 1e-6;
    });
    if (seen) continue;
    poses.push_back(p);
    actions.push_back(r.second);
  }
  return actions;
}

bool Replanner::tryLandings(int64_t k_now, double t0, int u, int invalid, const std::vector<int>& candidates,
                            StepChange kind, ReplanOutcome* out) {
  if (candidates.empty()) {
    addRefusal(kind, "none in the action set", out);
    return false;
  }
  const Stance s = stanceBefore(invalid);
  const Footstep support = plannedStep(invalid).foot.side == Side::kLeft ? s.right : s.left;
  const int previous = previousAction(s, support);
  const int64_t lift_off = liftOffCycle(invalid);
  std::vector<PlannedStep> prefix;
  for (int j = u; j < invalid; ++j) prefix.push_back(plannedStep(j));
  int checked = 0, spliced = 0;
  std::string why;
  for (int a : candidates) {
    if (checked == kLandingChecks || spliced == kLandingSplices) break;
    ++checked;
    // The step alone at its planned lift-off: cheap, and most candidates near an obstacle fail here.
    const StepValidity v = cycle_clock_ ? checker_->checkStepAt(support, previous, a, cycle_clock_(lift_off))
                                        : checker_->checkStep(support, previous, a);
    if (!v.valid()) continue;
    ++spliced;
    std::vector<PlannedStep> steps = prefix;
    steps.push_back({checker_->landing(support, a), a});
    if (spliceStop(k_now, t0, u, std::move(steps), kind, false, &why, nullptr, out)) return true;
  }
  std::ostringstream os;
  os << checked << " of " << candidates.size() << " landings checked, " << spliced << " free";
  if (spliced > 0) os << ", then " << why;
  addRefusal(kind, os.str(), out);
  return false;
}

bool Replanner::spliceStop(int64_t k_now, double t0, int u, std::vector<PlannedStep> steps, StepChange kind,
                           bool in_margins, std::string* why, bool* margins_refused, ReplanOutcome* out) {
  const int64_t k0 = spliceStart(k_now, t0, u);
  if (k0 > current_->trajectory.timing[u].swing_begin) {
    *why = "too late before step " + std::to_string(u);
    return false;
  }
  const Stance from = stanceBefore(u);
  Stance s = from;
  std::vector<Footstep> feet;
  for (const PlannedStep& p : steps) {
    feet.push_back(p.foot);
    s.land(p);
  }
  // The gait ends a walk at rest where its last step leaves the feet: bring the trailing foot beside the other one,
  // as it does itself for a stop right after the committed steps.
  if (!steps.empty()) {
    if (const std::optional<Footstep> closing = closingStep(s)) feet.push_back(*closing);
  }
  LowerBodyTrajectory stop;
  std::string error;
  const double t_gait = clock_();
  const GaitStatus g = generator_->splice(current_->trajectory, k0, feet, &stop, &error);
  out->splice_ms += 1e3 * elapsed(t_gait);
  const size_t kept = static_cast<size_t>(u) + steps.size();
  if (g != GaitStatus::kOk || stop.timing.size() < kept) {
    *why = g != GaitStatus::kOk ? "the gait refuses it: " + error : "the gait kept an unexpected number of steps";
    return false;
  }
  // The steps the gait adds to bring the feet together take the action that describes where they land.
  for (size_t j = kept; j < stop.timing.size(); ++j) {
    const Footstep& f = stop.footsteps[j + 2];
    steps.push_back({f, checker_->stanceAction(f, f.side == Side::kLeft ? s.right : s.left)});
    s.land(steps.back());
  }
  // Its steps have their times: checked at them (a moving obstacle that will have passed does not refuse it).
  std::vector<int64_t> lift_offs;
  for (size_t j = static_cast<size_t>(u); j < stop.timing.size(); ++j) lift_offs.push_back(stop.timing[j].swing_begin);
  const StepStatus status = stepsStatus(from, steps, lift_offs);
  const bool margins = status == StepStatus::kMovingObstacle;
  if (status != StepStatus::kValid && !(in_margins && margins)) {
    if (kind == StepChange::kStop) ++own_check_rejections_;
    if (margins && margins_refused) *margins_refused = true;
    *why = margins ? std::string("a step of it is in a moving obstacle's margins")
                   : std::string("a step of it fails the check: ") + toString(status);
    return false;
  }
  if (margins) out->message += "; the stop is in a moving obstacle's margins";
  std::vector<int> actions(current_->actions.begin(), current_->actions.begin() + u);
  for (const PlannedStep& p : steps) actions.push_back(p.action);
  emit(std::move(stop), std::move(actions), {}, true, out);
  out->change = kind;
  state_ = ReplannerState::kStopping;
  return true;
}

std::optional<Footstep> Replanner::closingStep(const Stance& s) const {
  const Footstep& lead = s.last_landed == Side::kLeft ? s.left : s.right;
  const Footstep& trailing = s.last_landed == Side::kLeft ? s.right : s.left;
  Footstep closing;
  closing.side = trailing.side;
  closing.pose = lead.pose.compose(Pose2D(0.0, sideSign(trailing.side) * checker_->feetSeparation(), 0.0));
  closing.apex_height = generator_->parameters().default_apex_height;
  const Pose2D rel = closing.pose.relative(trailing.pose);
  if (std::abs(rel.x) <= kSideBySide && std::abs(rel.y) <= kSideBySide && std::abs(rel.yaw) <= kSideBySideYaw)
    return std::nullopt;
  return closing;
}

int Replanner::previousAction(const Stance& s, const Footstep& support) const {
  const Footstep& other = support.side == Side::kLeft ? s.right : s.left;
  return s.last_action >= 0 && s.last_landed == support.side ? s.last_action : checker_->stanceAction(support, other);
}

void Replanner::describeChange(ReplanOutcome* out) {
  if (out->changed_step < 0) return;
  out->reason += out->change == StepChange::kNone ? std::string(", nothing could be changed")
                                                  : std::string(", change: ") + toString(out->change);
}

ReplanOutcome Replanner::update(int64_t k_now, const std::string& trigger) {
  const double t0 = clock_();
  ReplanOutcome out;
  if (!goal_) {
    if (!current_) state_ = ReplannerState::kIdle;
  } else {
    const bool walk_ended = current_ && walkEnded(k_now);
    if (walk_ended && endWalk(&out)) {
      // Goal reached: nothing to plan.
    } else if (!current_) {
      planFromRest(k_now, t0, trigger, walk_ended, &out);
    } else {
      updateWalk(k_now, t0, trigger, &out);
    }
  }
  out.total_ms = 1e3 * elapsed(t0);
  return out;
}

bool Replanner::walkEnded(int64_t k) const {
  const LowerBodyTrajectory& t = current_->trajectory;
  const double dt = generator_->parameters().dt;
  return stepInProgress(k) >= static_cast<int>(t.timing.size()) &&
         k + static_cast<int64_t>(std::ceil(params_.server_margin / dt)) >= t.endIndex() - 1;
}

bool Replanner::endWalk(ReplanOutcome* out) {
  const Stance s = stanceBefore(static_cast<int>(current_->trajectory.timing.size()));
  const bool was_stop = current_->stop;
  setStance(s.left, s.right);
  // Reached or not, judged from where the robot really stands.
  reanchor(out);
  if (plan_goal_anew_ || was_stop || !goalReachedFrom(stance_left_, stance_right_)) return false;
  state_ = ReplannerState::kGoalReached;
  return true;
}

void Replanner::planFromRest(int64_t k_now, double t0, const std::string& trigger, bool reanchor_tried,
                             ReplanOutcome* out) {
  // From rest: plan from the feet as measured when they disagree with the model (done by endWalk for a finished
  // walk).
  const bool reanchored = reanchor_tried ? out->reanchored : reanchor(out);
  if (!plan_goal_anew_ && state_ == ReplannerState::kGoalReached &&
      (!reanchored || goalReachedFrom(stance_left_, stance_right_))) {
    return;
  }
  // From standing: the whole budget is ours, the robot waits.
  PlanRequest req;
  req.left = stance_left_;
  req.right = stance_right_;
  req.goal = *goal_;
  plannedTolerance(&req);
  const PlannerParameters pp = queryParameters(std::min(planner_params_.time_budget, params_.max_budget), out);
  out->budget_ms = 1e3 * pp.time_budget;
  const std::string why = trigger.empty() ? "new goal" : trigger;
  out->reason = reanchored ? out->reason + "; " + (plan_goal_anew_ ? why : "correction walk") : why;
  out->first_uncommitted = 0;
  const PlanResult plan = FootstepPlanner(checker_, pp).plan(req);
  recordQuery(plan, out);
  if (plan.status == PlanStatus::kAlreadyAtGoal) {
    plan_goal_anew_ = false;
    state_ = ReplannerState::kGoalReached;
    return;
  }
  const bool dead_start = plan.status == PlanStatus::kTimeout && plan.tree_size <= planStarts(*checker_, req).size();
  if (dead_start && escapeFromRest(k_now, t0, req, out)) return;
  if (plan.status != PlanStatus::kSolved) {
    ++failures_;
    out->message = planFailure(plan) + (out->message.empty() ? "" : "; " + out->message);
  } else if (!stepsValid(Stance{stance_left_, stance_right_}, plan.steps)) {
    ++own_check_rejections_;
    out->message = kOwnCheckCollides;
  } else {
    startWalk(k_now, t0, plan, out);
    return;
  }
  state_ = ReplannerState::kFailed;
  plan_goal_anew_ = true;  // keep trying on later updates
}

bool Replanner::escapeFromRest(int64_t k_now, double t0, const PlanRequest& request, ReplanOutcome* out) {
  if (!escape_ || params_.escape_budget <= 0.0) return false;
  const auto field = buildCostToGo(*checker_, planner_params_, feetCentre(request.left, request.right), request.goal);
  const EscapeStepResult e =
      escape_->find(request, field.get(), ompl::base::timedPlannerTerminationCondition(params_.escape_budget));
  if (!e.found) {
    out->message = "no escape step either (" + std::to_string(e.checked) + " of " + std::to_string(e.candidates) +
                   " candidates walked, the last touches " + e.hit_body + ")";
    return false;
  }
  PlanResult plan;
  plan.status = PlanStatus::kSolved;
  plan.steps = {e.step};
  startWalk(k_now, t0, plan, out);
  if (!out->emitted) return false;
  current_->escape = true;
  current_->escape_map_revision = escape_->mapRevision();
  ++escapes_;
  out->escape = true;
  out->reason += "; no first step: escape step (" + std::to_string(e.checked) + " walked, " +
                 std::to_string(static_cast<int>(e.time_ms)) + " ms)";
  return true;
}

void Replanner::startWalk(int64_t k_now, double t0, const PlanResult& plan, ReplanOutcome* out) {
  WalkState initial = generator_->standingState(feetCentre(stance_left_, stance_right_));
  initial.feet[0] = stance_left_.pose;
  initial.feet[1] = stance_right_.pose;
  std::vector<int> actions;
  std::vector<PlannedStep> pending;
  const double dt = generator_->parameters().dt;
  const int64_t k0 = k_now + static_cast<int64_t>(std::ceil((elapsed(t0) + params_.server_margin) / dt));
  LowerBodyTrajectory t;
  std::string error;
  const double t_gait = clock_();
  const GaitStatus g = walkHorizon(
      plan.steps, params_.horizon_steps,
      [&](const std::vector<Footstep>& feet, LowerBodyTrajectory* out_t, std::string* e) {
        return generator_->generate(initial, feet, k0, out_t, e);
      },
      &t, &actions, &pending, &error);
  out->splice_ms = 1e3 * elapsed(t_gait);
  if (g != GaitStatus::kOk) {
    ++failures_;
    out->message = "gait: " + error;
    state_ = ReplannerState::kFailed;
    plan_goal_anew_ = true;  // keep trying on later updates
    return;
  }
  emit(std::move(t), std::move(actions), std::move(pending), false, out);
  plan_goal_anew_ = false;
  state_ = ReplannerState::kExecuting;
}

void Replanner::updateWalk(int64_t k_now, double t0, const std::string& trigger, ReplanOutcome* out) {
  if (current_->escape) {
    // One step, committed at once and refused by the swept volumes by construction: walked to its end, its motion
    // checked again whenever the map changed (a step that now collides cannot be changed any more: lost).
    if (escape_->mapRevision() != current_->escape_map_revision) {
      current_->escape_map_revision = escape_->mapRevision();
      const Stance s = stanceBefore(0);
      if (!escape_->stillFree(s.left, s.right, plannedStep(0))) reportLost(0, "escape step now collides", out);
    }
    return;
  }
  warnings_.forgetBefore(k_now);
  if (reactInsideCommitHorizon(k_now, t0, trigger, out)) return;
  const std::string lost = out->committed_lost ? out->message : "";  // said first, whatever happens below
  // Revalidate what may still change.
  const int n = static_cast<int>(current_->trajectory.timing.size());
  const int u = firstUncommitted(k_now);
  out->first_uncommitted = u;
  StepValidity v;
  const int invalid = firstInvalid(u, &v);
  out->invalid_step = invalid;
  const bool after_failure = state_ == ReplannerState::kStopping || state_ == ReplannerState::kFailed;
  if (invalid >= 0 || plan_goal_anew_ || after_failure) {
    Footstep landing;
    if (invalid >= 0) {
      noteCollision(invalid, v, k_now);
      landing = plannedStep(invalid).foot;  // before the reaction replaces the trajectory
    }
    replanWalk(k_now, t0, u, invalid, v.status, trigger, after_failure, out);
    if (invalid >= 0) {
      describeChange(out);
      noteAnswer(landing, out);
    }
  } else if (!current_->pending.empty() && !current_->stop && n - u < params_.extend_below) {
    // The gait horizon runs short: walk on into the pending steps (no planning, they were just revalidated).
    walkOn(k_now, t0, u, out);
  } else if (u < n && clock_() - last_improvement_ >= params_.improvement_period && params_.improvement_budget > 0.0) {
    improveWalk(k_now, t0, u, out);
  }
  if (!lost.empty() && out->message != lost) out->message = lost + (out->message.empty() ? "" : "; " + out->message);
}

void Replanner::replanWalk(int64_t k_now, double t0, int u, int invalid, StepStatus why, const std::string& trigger,
                           bool after_failure, ReplanOutcome* out) {
  if (invalid >= 0) {
    out->changed_step = invalid;
    out->reason = "step " + std::to_string(invalid) + " now " + toString(why);
    if (!trigger.empty()) out->reason = trigger + ": " + out->reason;
  } else if (plan_goal_anew_) {
    out->reason = "goal changed";
  } else {
    out->reason = "retry after failure";
  }
  double budget = budgetLeft(k_now, t0, u, 1e9);
  // A step became invalid: a short first query answers most cases at once. When it finds nothing, a stop goes out
  // within the reaction time and the next update() searches on with the whole budget.
  const bool reaction = invalid >= 0 && params_.reaction_budget > 0.0 && budget > params_.reaction_budget;
  if (reaction) budget = params_.reaction_budget;
  out->budget_ms = 1e3 * budget;
  // A search on answers no change: an update waiting behind it may end it, but not always (searchOnPreemptible).
  const bool searching_on = after_failure && invalid < 0 && !plan_goal_anew_;
  const bool preemptible = preemption_ && searching_on && searchOnPreemptible();
  const Stance stance = stanceBefore(u);
  if (budget < kMinBudget) {
    out->message = "no time left before step " + std::to_string(u);
    ++failures_;
    changeOrKeep(k_now, t0, u, invalid, out->message, out);
    return;
  }
  PlanResult plan = queryFrom(stance, u, budget, false, preemptible, out);
  out->preempted = preemptible && preemption_();
  if (out->preempted) ++preemptions_;
  if (searching_on) {
    if (out->preempted && plan.status != PlanStatus::kSolved) {
      if (preempted_in_row_++ == 0) preempted_since_ = t0;
      out->message =
          "searching on: preempted by an environment update (" + std::to_string(preempted_in_row_) + " in a row)";
      out->search_pending = true;
      return;
    }
    preempted_in_row_ = 0;
  }
  if (reaction && plan.status == PlanStatus::kTimeout) {
    changeOrKeep(k_now, t0, u, invalid, "no plan within the reaction budget", out);
    if (out->emitted) {
      out->message = std::string("no plan within the reaction budget: ") + toString(out->change) + " at step " +
                     std::to_string(invalid) + ", searching on";
      out->search_pending = true;
      return;
    }
    // No change could go out (too late, or the gait or the check refused them): the invalid step is still in the
    // trajectory, so search on now with the whole budget, as without a reaction; what it finds or tries is what
    // counts.
    out->refused.clear();
    const double rest = budgetLeft(k_now, t0, u, 1e9);
    if (rest >= kMinBudget) {
      out->budget_ms += 1e3 * rest;
      plan = queryFrom(stance, u, rest, false, preemptible, out);
    }
  }
  if (plan.status != PlanStatus::kSolved) {
    ++failures_;
    out->message = planFailure(plan);
    plan_goal_anew_ = false;  // answered: the stop's state carries the retry
    changeOrKeep(k_now, t0, u, invalid, out->message, out);
    if (plan.status == PlanStatus::kGoalInvalid || plan.status == PlanStatus::kGoalOutsideMap ||
        plan.status == PlanStatus::kInvalidInput) {
      state_ = ReplannerState::kFailed;
    }
    return;
  }
  takePlan(k_now, t0, u, invalid, stance, plan, out);
}

bool Replanner::reactInsideCommitHorizon(int64_t k_now, double t0, const std::string& trigger, ReplanOutcome* out) {
  const int i = stepInProgress(k_now), u = firstUncommitted(k_now);
  StepValidity v;
  const int c = i < u ? firstInvalid(i, &v, u) : -1;
  if (c < 0) return false;
  out->committed_invalid = c;
  noteCollision(c, v, k_now);
  const Footstep landing = plannedStep(c).foot;  // before the reaction replaces the trajectory
  const StepStatus why = v.status;
  const std::string what = "committed step " + std::to_string(c) + " now " + toString(why);
  const LowerBodyTrajectory& t = current_->trajectory;
  if (k_now >= t.timing[c].swing_begin) {
    // In the air already: its landing cannot change. The steps after it still can.
    reportLost(c, what + ": its swing is under way", out);
    return false;
  }
  if (spliceStart(k_now, t0, c) > spliceLimit(c)) {
    reportLost(c,
               what + ": too late to change, its lift-off is " +
                   std::to_string(static_cast<int>(1e3 * (t.timing[c].swing_begin - k_now) * t.dt)) + " ms away",
               out);
    return false;
  }
  // The earliest step a splice reaches: replan from it as from an invalid first uncommitted step (reaction budget,
  // then feet together before it).
  const uint32_t id = last_id_;
  std::optional<EmittedPlan> later = spliceIntoPlayed(k_now, t0, c);
  replanWalk(k_now, t0, c, c, why, trigger, false, out);
  out->reason = (trigger.empty() ? "" : trigger + ": ") + what;
  const bool sent = out->emitted && last_id_ != id;
  if (later && !sent) current_ = std::move(later);  // nothing replaces it: the controller still plays it
  if (sent) {  // emitted from stanceBefore(c): step c is replaced, its steps checked
    out->committed_saved = true;
    ++committed_saved_;
    describeChange(out);
    noteAnswer(landing, out);
  } else {
    out->change = StepChange::kNone;
    describeChange(out);
    const std::string why = out->refused.empty() ? out->message : out->refused;
    reportLost(c, what + ": no change could be sent" + (why.empty() ? "" : " (" + why + ")"), out);
  }
  return true;
}

std::optional<Replanner::EmittedPlan> Replanner::spliceIntoPlayed(int64_t k_now, double t0, int c) {
  const int64_t k0 = spliceStart(k_now, t0, c);
  if (current_->trajectory.contains(k0)) return std::nullopt;
  // The controller plays at k0 the last plan emitted that starts there or before.
  auto played = std::find_if(earlier_.rbegin(), earlier_.rend(),
                             [k0](const EmittedPlan& p) { return p.trajectory.start_index <= k0; });
  if (played == earlier_.rend() || !played->trajectory.contains(k0) ||
      played->trajectory.timing.size() <= static_cast<size_t>(c))
    return std::nullopt;
  const Footstep& mine = current_->trajectory.footsteps[static_cast<size_t>(c) + 2];
  const Footstep& theirs = played->trajectory.footsteps[static_cast<size_t>(c) + 2];
  if (mine.side != theirs.side || std::hypot(mine.pose.x - theirs.pose.x, mine.pose.y - theirs.pose.y) > 1e-9)
    return std::nullopt;
  std::optional<EmittedPlan> later = std::move(current_);
  current_ = *played;
  return later;
}

void Replanner::reportLost(int step, const std::string& why, ReplanOutcome* out) {
  out->committed_lost = true;
  out->message = why;
  const Footstep landing = plannedStep(step).foot;
  const bool same = lost_landing_ && lost_landing_->side == landing.side &&
                    std::hypot(lost_landing_->pose.x - landing.pose.x, lost_landing_->pose.y - landing.pose.y) < 1e-9;
  if (same) return;
  lost_landing_ = landing;
  ++committed_lost_;
  kLog.warn("%s", why.c_str());
}

void Replanner::walkOn(int64_t k_now, double t0, int u, ReplanOutcome* out) {
  out->reason = "walking on: " + std::to_string(current_->pending.size()) + " pending steps";
  std::vector<PlannedStep> rest;
  for (int j = u; j < plannedStepCount(); ++j) rest.push_back(plannedStep(j));
  spliceFrom(k_now, t0, u, std::move(rest), false, params_.horizon_steps, -1, out);
}

void Replanner::improveWalk(int64_t k_now, double t0, int u, ReplanOutcome* out) {
  out->reason = "looking for a shorter plan";
  const double budget = budgetLeft(k_now, t0, u, params_.improvement_budget);
  out->budget_ms = 1e3 * budget;
  // Optional: an update waiting behind it may end it.
  const bool preemptible = static_cast<bool>(preemption_);
  const Stance stance = stanceBefore(u);
  if (budget < kMinBudget) {
    out->message = "no time left before step " + std::to_string(u);
    return;
  }
  const PlanResult plan = queryFrom(stance, u, budget, true, preemptible, out);
  out->preempted = preemptible && preemption_();
  if (out->preempted) ++preemptions_;
  // Preempted, a shorter plan found is dropped too: its splice would delay the waiting update, which may
  // invalidate it, and the next search for a shorter plan comes soon.
  if (plan.status != PlanStatus::kSolved || out->preempted ||
      plan.cost > params_.shorter_plan_ratio * remainingCost(u)) {
    out->reason.clear();  // nothing better: nothing happened
    return;
  }
  out->reason = "shorter plan found";
  takePlan(k_now, t0, u, -1, stance, plan, out);
}

double Replanner::budgetLeft(int64_t k_now, double t0, int u, double cap) const {
  const double dt = generator_->parameters().dt;
  const double b = (spliceLimit(u) - k_now) * dt - params_.server_margin - params_.generation_reserve - elapsed(t0);
  return std::min({b, params_.max_budget, cap});
}

int64_t Replanner::spliceLimit(int u) const {
  const LowerBodyTrajectory& t = current_->trajectory;
  return u < static_cast<int>(t.timing.size()) ? t.timing[u].swing_begin : t.endIndex() - 1;
}

int64_t Replanner::spliceStart(int64_t k_now, double t0, int u) const {
  const LowerBodyTrajectory& t = current_->trajectory;
  const int64_t k_emit = k_now + static_cast<int64_t>(std::ceil((elapsed(t0) + params_.server_margin) / t.dt));
  return std::max(k_emit, u > 0 ? t.timing[u - 1].swing_begin + 1 : t.start_index);
}

bool Replanner::searchOnPreemptible() const {
  // Now and then a search on runs to its end, or something that never stops moving would keep the robot standing.
  return params_.max_search_preemption > 0.0 &&
         (preempted_in_row_ == 0 || clock_() - preempted_since_ < params_.max_search_preemption);
}

PlanResult Replanner::queryFrom(const Stance& stance, int u, double budget, bool improvement, bool preemptible,
                                ReplanOutcome* out) {
  PlannerParameters pp = queryParameters(budget, out);
  pp.improvement_time = improvement ? budget : std::min(pp.improvement_time, budget);
  if (improvement) last_improvement_ = clock_();
  const FootstepPlanner planner(checker_, pp);
  const PlanRequest request = requestFrom(stance, u > 0);
  const PlanResult r =
      preemptible ? planner.plan(request, ompl::base::PlannerTerminationCondition(preemption_)) : planner.plan(request);
  recordQuery(r, out);
  return r;
}

void Replanner::takePlan(int64_t k_now, double t0, int u, int invalid, const Stance& stance, const PlanResult& plan,
                         ReplanOutcome* out) {
  if (!stepsValid(stance, plan.steps)) {
    ++own_check_rejections_;
    out->message = kOwnCheckCollides;
    changeOrKeep(k_now, t0, u, invalid, kOwnCheckCollides, out);
    return;
  }
  if (spliceFrom(k_now, t0, u, plan.steps, true, replanHorizon(), invalid, out)) plan_goal_anew_ = false;
}

bool Replanner::spliceFrom(int64_t k_now, double t0, int u, std::vector<PlannedStep> steps, bool stop_on_failure,
                           int horizon, int invalid, ReplanOutcome* out) {
  const int64_t k_limit = spliceLimit(u);
  const int64_t k0 = spliceStart(k_now, t0, u);
  if (k0 > k_limit || !current_->trajectory.contains(k0)) {
    out->message = "plan found too late for step " + std::to_string(u);
    // Walking on can wait for the next step: the trajectory ends at rest by itself.
    if (!stop_on_failure) return false;
    ++failures_;
    changeOrKeep(k_now, t0, u, invalid, out->message, out);
    return false;
  }
  std::vector<PlannedStep> pending;
  std::vector<int> walked;
  LowerBodyTrajectory t;
  std::string error;
  const double t_gait = clock_();
  const GaitStatus g = walkHorizon(
      steps, horizon,
      [&](const std::vector<Footstep>& feet, LowerBodyTrajectory* out_t, std::string* e) {
        return generator_->splice(current_->trajectory, k0, feet, out_t, e);
      },
      &t, &walked, &pending, &error);
  out->splice_ms = 1e3 * elapsed(t_gait);
  std::vector<int> actions(current_->actions.begin(), current_->actions.begin() + u);
  actions.insert(actions.end(), walked.begin(), walked.end());
  if (g != GaitStatus::kOk || t.timing.size() != actions.size()) {
    ++failures_;
    out->message = g != GaitStatus::kOk ? "gait: " + error : "splice kept an unexpected number of steps";
    if (stop_on_failure) {
      changeOrKeep(k_now, t0, u, invalid, out->message, out);
    } else {
      // The pending steps cannot be walked from here: stop at the trajectory's end and plan again.
      current_->pending.clear();
      state_ = ReplannerState::kStopping;
    }
    return false;
  }
  emit(std::move(t), std::move(actions), std::move(pending), false, out);
  if (invalid >= 0) out->change = StepChange::kWayOn;
  state_ = ReplannerState::kExecuting;
  return true;
}

}  // namespace replan
