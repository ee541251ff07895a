#include "replan_core/planner/footstep_rrt.h"

#include <ompl/control/PathControl.h>

#include <algorithm>
#include <cmath>

#include "replan_core/planner/footstep_goal.h"
#include "replan_core/planner/footstep_state_space.h"

namespace replan {

namespace ob = ompl::base;
namespace oc = ompl::control;

namespace {
// Probability that a random target's heading is the direction of travel from the nearest stance: footsteps walk
// forwards far more easily than sideways, so most targets ask for that.
constexpr double kHeadingTowardsTarget = 0.7;
constexpr double kGridCell = 0.25;  // m
constexpr int kMaxConnectSteps = 100;
// The walk down the cost-to-go field pursues points this far apart along the field's path.
constexpr double kFieldWaypointSpacing = 0.25;  // m
constexpr size_t kMaxFieldWaypoints = 400;
// extend() results besides a new motion's index.
constexpr int kFailed = -1;
constexpr int kStalled = -2;
constexpr int kSolved = -3;
constexpr int kBlocked = -4;  // no valid action among those checked, or the landing is a dead end

Pose2D midpoint(const Footstep& a, const Footstep& b) {
  return Pose2D(0.5 * (a.pose.x + b.pose.x), 0.5 * (a.pose.y + b.pose.y),
                wrapAngle(a.pose.yaw + 0.5 * wrapAngle(b.pose.yaw - a.pose.yaw)));
}
// Far from a target the robot should face its way there; close to it, take the target's own heading.
constexpr double kFaceTravelBeyond = 0.6;  // m

// `forwards`: face the way of travel, never walk backwards (a target down a long path: the back steps are short).
Pose2D travelTarget(const Pose2D& from, const Pose2D& target, bool forwards = false) {
  const double d = std::hypot(target.x - from.x, target.y - from.y);
  if (d <= kFaceTravelBeyond) return target;
  const double heading = std::atan2(target.y - from.y, target.x - from.x);
  if (forwards) return Pose2D(target.x, target.y, heading);
  // Walking backwards is allowed when the target faces away (a goal behind): keep the closer of the two headings.
  const double back = wrapAngle(heading + M_PI);
  const double yaw =
      std::abs(wrapAngle(heading - from.yaw)) <= std::abs(wrapAngle(back - from.yaw)) + 0.5 ? heading : back;
  return Pose2D(target.x, target.y, yaw);
}
}  // namespace

FootstepRrt::FootstepRrt(const oc::SpaceInformationPtr& si, std::shared_ptr<const StepChecker> checker,
                         std::shared_ptr<const ActionTable> table, const PlannerParameters& params,
                         const Eigen::AlignedBox2d& sampling_box, const Eigen::AlignedBox2d& floor,
                         std::vector<Footstep> other_feet, std::vector<int> root_actions,
                         std::shared_ptr<const CostToGo> cost_to_go)
    : ob::Planner(si, "FootstepRRT"),
      csi_(si.get()),
      checker_(checker),
      table_(table),
      params_(params),
      box_(sampling_box),
      floor_(floor),
      other_feet_(std::move(other_feet)),
      root_actions_(std::move(root_actions)),
      sampler_(si.get(), checker, table, params.yaw_weight, params.checks_per_extension, params.crossing_rank_penalty),
      crossing_(checker, table),
      rng_(params.seed),
      grid_(kGridCell, params.yaw_weight),
      cost_to_go_(std::move(cost_to_go)) {
  sampler_.setProfile(&profile_);
  specs_.approximateSolutions = false;
  specs_.directed = true;
  specs_.multithreaded = false;
}

void FootstepRrt::clear() {
  ob::Planner::clear();
  tree_.clear();
  grid_.clear();
  goal_tried_.clear();
  by_cost_to_go_ = decltype(by_cost_to_go_)();
  best_steps_.clear();
  have_solution_ = false;
  stats_ = FootstepRrtStats();
}

double FootstepRrt::elapsed() const { return ompl::time::seconds(ompl::time::now() - start_time_); }

double FootstepRrt::heuristicSteps(const Pose2D& centre) const {
  const double d = std::hypot(centre.x - goal_->goal().x, centre.y - goal_->goal().y) - goal_->toleranceXy();
  // Every plan ends with the closing step.
  return (d > 0.0 ? std::ceil(d / table_->maxCentreAdvance()) : 0.0) + 1.0;
}

Pose2D FootstepRrt::goalTarget(const Pose2D& centre, bool guided) const {
  if (!guided) return goal_->goal();
  const Eigen::Vector2d p = cost_to_go_->descentPoint(centre.position(), params_.guide_lookahead);
  const Pose2D& g = goal_->goal();
  if ((p - g.position()).norm() < 1e-9) return g;
  return Pose2D(p.x(), p.y(), std::atan2(p.y() - centre.y, p.x() - centre.x));
}

int FootstepRrt::goalConnectFrom(bool guided) {
  PhaseProfile::Scope scope(&profile_, PlannerPhase::kNearest);
  auto tried = [&](int id) { return static_cast<size_t>(id) < goal_tried_.size() && goal_tried_[id]; };
  if (!guided) {
    int near = grid_.nearest(goal_->goal(), nullptr, &goal_tried_);
    if (near < 0) {
      std::fill(goal_tried_.begin(), goal_tried_.end(), 0);
      near = grid_.nearest(goal_->goal(), nullptr);
    }
    return near;
  }
  while (!by_cost_to_go_.empty() && tried(by_cost_to_go_.top().second)) by_cost_to_go_.pop();
  if (by_cost_to_go_.empty()) {
    // Every stance tried: start over from all of them.
    std::fill(goal_tried_.begin(), goal_tried_.end(), 0);
    const double sep = table_->separation();
    for (size_t i = 0; i < tree_.size(); ++i) {
      by_cost_to_go_.emplace(cost_to_go_->value(stanceCentre(tree_[i].support, sep).position()), static_cast<int>(i));
    }
  }
  return by_cost_to_go_.top().second;
}

void FootstepRrt::recordSolution(int motion_index, const Footstep& closing, int closing_action, double cost,
                                 double length) {
  std::vector<int> chain;
  for (int i = motion_index; i >= 0; i = tree_[i].parent) chain.push_back(i);
  std::reverse(chain.begin(), chain.end());
  std::vector<std::pair<Footstep, int>> steps;
  for (size_t k = 1; k < chain.size(); ++k) steps.emplace_back(tree_[chain[k]].support, tree_[chain[k]].action);
  steps.emplace_back(closing, closing_action);
  storeSolution(chain.front(), steps, cost, length);
}

void FootstepRrt::storeSolution(int root, const std::vector<std::pair<Footstep, int>>& steps, double cost,
                                double length) {
  best_root_ = root;
  best_steps_ = steps;
  auto path = std::make_shared<oc::PathControl>(si_);
  ob::State* state = si_->allocState();
  oc::Control* control = csi_->allocControl();
  footstepToState(roots_[root], state);
  path->append(state);
  for (const auto& st : steps) {
    footstepToState(st.first, state);
    actionToControl(st.second, control);
    path->append(state, control, 1.0);
  }
  si_->freeState(state);
  csi_->freeControl(control);

  pdef_->clearSolutionPaths();
  pdef_->addSolutionPath(path, false, 0.0, getName());
  const double now = elapsed();
  if (!have_solution_) stats_.first_solution_s = now;
  stats_.best_solution_s = now;
  stats_.best_cost = cost;
  stats_.best_length = length;
  ++stats_.solutions;
  best_cost_ = cost;
  have_solution_ = true;
}

bool FootstepRrt::closeFrom(const Footstep& support, int previous_action, double step_cost, double length,
                            const Pose2D& mid, Footstep* closing, int* action, double* cost_out, double* length_out) {
  // The closing steps that land within tolerance, the most accurate first: the robot ends a few mm and a few
  // hundredths of a radian off its plan, which must not take a plan at the edge of the tolerance out of it.
  closing_candidates_.clear();
  for (int a : table_->closingActions(support.side)) {
    const Pose2D m = midpoint(support, checker_->landing(support, a));
    if (goal_->accepts(m)) closing_candidates_.emplace_back(goal_->error(m), a);
  }
  std::sort(closing_candidates_.begin(), closing_candidates_.end());
  for (const auto& candidate : closing_candidates_) {
    const int a = candidate.second;
    const Footstep c = checker_->landing(support, a);
    const Pose2D m = midpoint(support, c);
    const double l = length + std::hypot(m.x - mid.x, m.y - mid.y);
    const double cost = step_cost + table_->stepCost(a) + params_.length_weight * l;
    if (have_solution_ && cost >= best_cost_ * params_.min_improvement) continue;
    ++stats_.step_checks;
    PhaseProfile::Scope scope(&profile_, PlannerPhase::kStepChecks);
    if (!checker_->checkStep(support, previous_action, a).valid()) continue;
    *closing = c;
    *action = a;
    *cost_out = cost;
    *length_out = l;
    return true;
  }
  return false;
}

bool FootstepRrt::smoothBest(double lookahead) {
  if (!have_solution_) return false;
  const double sep = table_->separation();
  // Waypoints: the stance centres of the best plan, ending at the goal.
  std::vector<Pose2D> waypoints;
  for (const auto& st : best_steps_) waypoints.push_back(stanceCentre(st.first, sep));
  waypoints.back() = goal_->goal();
  return pursue(best_root_, waypoints, lookahead, best_steps_.size());
}

bool FootstepRrt::walkDownField() {
  if (!cost_to_go_) return false;
  const double sep = table_->separation();
  bool found = false;
  for (size_t r = 0; r < roots_.size(); ++r) {
    std::vector<Pose2D> waypoints;
    Eigen::Vector2d p = stanceCentre(roots_[r], sep).position();
    for (size_t i = 0; i < kMaxFieldWaypoints; ++i) {
      const Eigen::Vector2d next = cost_to_go_->descentPoint(p, kFieldWaypointSpacing);
      if ((next - goal_->goal().position()).norm() < 1e-9) break;
      waypoints.emplace_back(next.x(), next.y(), std::atan2(next.y() - p.y(), next.x() - p.x()));
      p = next;
    }
    waypoints.push_back(goal_->goal());
    // Room for a walk of short steps along the field's path (every step advances a third of the longest one).
    const size_t max_steps =
        static_cast<size_t>(3.0 * waypoints.size() * kFieldWaypointSpacing / table_->maxCentreAdvance()) + 8;
    found = pursue(static_cast<int>(r), waypoints, params_.guide_lookahead, max_steps, true) || found;
  }
  return found;
}

bool FootstepRrt::pursue(int root, const std::vector<Pose2D>& waypoints, double lookahead, size_t max_steps,
                         bool forwards) {
  const double sep = table_->separation();
  Footstep support = roots_[root];
  int previous = root_actions_[root];
  Pose2D mid = midpoint(support, other_feet_[root]);
  double length = 0.0, step_cost = 0.0;
  std::vector<std::pair<Footstep, int>> steps;
  size_t k = 0;
  while (steps.size() + 1 < max_steps) {
    const Pose2D centre = stanceCentre(support, sep);
    if (std::hypot(centre.x - goal_->goal().x, centre.y - goal_->goal().y) <= goal_->toleranceXy() + 0.02) {
      Footstep closing;
      int a = -1;
      double cost = 0.0, l = 0.0;
      if (closeFrom(support, previous, step_cost, length, mid, &closing, &a, &cost, &l)) {
        steps.emplace_back(closing, a);
        storeSolution(root, steps, cost, l);
        return true;
      }
    }
    while (k + 1 < waypoints.size() && std::hypot(waypoints[k].x - centre.x, waypoints[k].y - centre.y) < lookahead) {
      ++k;
    }
    const int64_t checks_before = sampler_.checks();
    // Right behind a bar the regular steps' shared lift-off collides: only a crossing can leave, try those alone.
    bool own_only = false;
    if (crossing_.ownLiftOffFollows(previous)) {
      ++stats_.step_checks;
      PhaseProfile::Scope scope(&profile_, PlannerPhase::kStepChecks);
      own_only = !checker_->checkLiftOff(support, previous).valid();
    }
    // A crossing only where nothing regular can leave (own_only) or to go on with one begun: a prep that ranks well on
    // open floor (it brings the feet parallel) would string a crossing where there is no bar.
    const bool crossing_ok = own_only || table_->isCrossing(previous);
    const int a = sampler_.bestValidAction(support, previous, travelTarget(centre, waypoints[k], forwards), nullptr,
                                           nullptr, false, own_only,
                                           [&](int action) { return crossing_ok || !table_->isCrossing(action); });
    stats_.step_checks += sampler_.checks() - checks_before;
    if (a < 0) return false;
    step_cost += table_->stepCost(a);
    const Footstep next = checker_->landing(support, a);
    const Pose2D m = midpoint(support, next);
    length += std::hypot(m.x - mid.x, m.y - mid.y);
    mid = m;
    support = next;
    previous = a;
    steps.emplace_back(next, a);
  }
  return false;
}

bool FootstepRrt::tryClose(int motion_index) {
  const Motion& m = tree_[motion_index];
  Footstep closing;
  int a = -1;
  double cost = 0.0, length = 0.0;
  if (!closeFrom(m.support, m.action, m.step_cost, m.length, m.mid, &closing, &a, &cost, &length)) return false;
  recordSolution(motion_index, closing, a, cost, length);
  // Pursue the new plan's own waypoints: straightens the RRT's detours while keeping its way around obstacles.
  for (double lookahead : {1.0, 0.6, 0.3}) smoothBest(lookahead);
  return true;
}

bool FootstepRrt::growTree(const ob::PlannerTerminationCondition& ptc, bool* stop) {
  tree_.clear();
  grid_.clear();
  goal_tried_.clear();
  by_cost_to_go_ = decltype(by_cost_to_go_)();
  const double sep = table_->separation();
  for (size_t i = 0; i < roots_.size(); ++i) {
    Motion root;
    root.support = roots_[i];
    root.mid = midpoint(roots_[i], other_feet_[i]);
    root.action = root_actions_[i];
    ++stats_.step_checks;
    {
      PhaseProfile::Scope scope(&profile_, PlannerPhase::kStepChecks);
      root.lift_off_free = checker_->checkLiftOff(roots_[i], root.action).valid();
    }
    root.own_lift_off_only = !root.lift_off_free && crossing_.ownLiftOffFollows(root.action);
    pushMotion(std::move(root), stanceCentre(roots_[i], sep));
  }
  for (size_t i = 0; i < roots_.size(); ++i) {
    if (tryClose(static_cast<int>(i))) return true;
  }
  while (true) {
    if (ptc()) {
      *stop = true;
      return false;
    }
    if (params_.max_iterations > 0 && stats_.iterations >= params_.max_iterations) {
      *stop = true;
      return false;
    }
    if (have_solution_ && elapsed() - stats_.first_solution_s >= params_.improvement_time) {
      *stop = true;
      return false;
    }
    Pose2D target;
    const bool towards_goal = rng_.uniform01() < params_.goal_bias;
    if (!towards_goal) {
      PhaseProfile::Scope scope(&profile_, PlannerPhase::kSampling);
      const Eigen::AlignedBox2d& box = rng_.uniform01() < params_.global_sampling ? floor_ : box_;
      target = Pose2D(rng_.uniformReal(box.min().x(), box.max().x()), rng_.uniformReal(box.min().y(), box.max().y()),
                      rng_.uniformReal(-M_PI, M_PI));
    }
    // Guided, goal-directed connects alternate between the field's descent and the straight line to the goal: the
    // field sees bars as costly floor, and where it leads into a crossing the swept volumes refuse, the straight
    // connect still tries the crossings the unguided planner finds.
    const bool guided = cost_to_go_ && towards_goal && (guided_turn_ = !guided_turn_);
    int near = -1;
    if (towards_goal) {
      near = goalConnectFrom(guided);
    } else {
      PhaseProfile::Scope scope(&profile_, PlannerPhase::kNearest);
      near = grid_.nearest(target, nullptr);
    }
    const Pose2D c = stanceCentre(tree_[near].support, sep);
    // The domain speeds up the first solution in narrow spaces; the anytime search after it looks for shortcuts
    // through the whole space, where bounded stances would hold it back.
    if (!towards_goal && !have_solution_ && tree_[near].bounded && params_.dynamic_domain > 0.0) {
      if (std::hypot(target.x - c.x, target.y - c.y) > params_.dynamic_domain) {
        ++stats_.outside_domain;  // not an iteration: nothing was tried (the goal-biased ones always are)
        continue;
      }
    }
    ++stats_.iterations;
    if (!towards_goal && rng_.uniform01() < kHeadingTowardsTarget) {
      if (std::hypot(target.x - c.x, target.y - c.y) > 1e-6) target.yaw = std::atan2(target.y - c.y, target.x - c.x);
    }
    // Towards the goal the tree connects (keeps stepping while it gets closer); elsewhere it takes one step.
    int from = near;
    const int max_steps = towards_goal ? kMaxConnectSteps : 1;
    for (int k = 0; k < max_steps; ++k) {
      if (towards_goal) target = goalTarget(stanceCentre(tree_[from].support, sep), guided);
      const int next = extend(from, target, guided);
      if (next == kSolved) {
        if (params_.improvement_time <= 0.0 || best_steps_.size() <= lower_bound_steps_) *stop = true;
        return true;
      }
      if (next < 0) {
        // Only the world blocks a stance; duplicates and the anytime bound say nothing about its surroundings.
        if (next == kBlocked) tree_[static_cast<size_t>(from)].bounded = true;
        // Guided, every stance a connect stops at is passed over next time: the lowest stance on the field would
        // otherwise draw every goal-directed connect, each trying its next-ranked actions into the same wall.
        if (towards_goal && (guided || ((next == kBlocked || next == kFailed) && k == 0))) {
          if (goal_tried_.size() < tree_.size()) goal_tried_.resize(tree_.size(), 0);
          goal_tried_[static_cast<size_t>(from)] = 1;
          ++stats_.goal_exhausted;
        }
        break;
      }
      from = next;
    }
  }
}

int FootstepRrt::extend(int from_index, const Pose2D& target, bool forwards) {
  const double sep = table_->separation();
  const int64_t checks_before = sampler_.checks();
  const Pose2D from_centre = stanceCentre(tree_[from_index].support, sep);
  const Pose2D aim = travelTarget(from_centre, target, forwards);
  // A landing the tree already holds, or one no step can leave (it would be the nearest stance of many later
  // targets, each extension from it failing), is passed over for the next-ranked action.
  bool blocked = false;
  Footstep landing;  // of the last action offered: the chosen one's when the sampler returns
  Pose2D centre;
  bool own_lift_off_only = false;
  CrossingSteps crossing;  // found from an own-lift-off landing: added right after it
  auto landing_ok = [&](int action) {
    landing = checker_->landing(tree_[from_index].support, action);
    centre = stanceCentre(landing, sep);
    if (holds(landing, centre)) return false;
    ++stats_.step_checks;
    own_lift_off_only = false;
    bool lift_off_free;
    {
      PhaseProfile::Scope scope(&profile_, PlannerPhase::kStepChecks);
      lift_off_free = checker_->checkLiftOff(landing, action).valid();
    }
    if (!lift_off_free) {
      // Right behind a bar only a crossing leaves: kept with it, or not at all (a stance that only a crossing could
      // leave would be the nearest of many later targets, and most of them lie behind walls, not bars).
      if (crossing_.ownLiftOffFollows(action) && findCrossing(landing, action, target, &crossing)) {
        own_lift_off_only = true;
        return true;
      }
      ++stats_.dead_ends;
      blocked = true;
      return false;
    }
    return true;
  };
  StepValidity failure;
  failure.status = StepStatus::kValid;
  const int a = sampler_.bestValidAction(tree_[from_index].support, tree_[from_index].action, aim,
                                         &tree_[from_index].used, &failure, tree_[from_index].lift_off_free,
                                         tree_[from_index].own_lift_off_only, landing_ok);
  stats_.step_checks += sampler_.checks() - checks_before;
  // Only the world blocks a stance; duplicates say nothing about its surroundings.
  if (a < 0) {
    if (!blocked && failure.valid()) return kFailed;
    const int crossed = extendCrossing(from_index, target);
    return crossed == kFailed ? kBlocked : crossed;
  }
  Motion m = makeMotion(from_index, landing, a, !own_lift_off_only);
  m.own_lift_off_only = own_lift_off_only;
  if (have_solution_ && m.cost + heuristicSteps(centre) >= best_cost_ * params_.min_improvement) return kFailed;
  // A connect that stops getting closer to its target is going nowhere.
  const bool closer = grid_.distance(centre, target) < grid_.distance(from_centre, target);
  const int id = pushMotion(std::move(m), centre);
  if (own_lift_off_only) return addCrossing(id, crossing);
  if (closesAt(id, centre)) return kSolved;
  return closer ? id : kStalled;
}

bool FootstepRrt::holds(const Footstep& landing, const Pose2D& centre) {
  PhaseProfile::Scope scope(&profile_, PlannerPhase::kNearest);
  double d_known = 0.0;
  const int known = grid_.nearest(centre, &d_known);
  return known >= 0 && d_known < params_.duplicate_distance && tree_[known].support.side == landing.side;
}

FootstepRrt::Motion FootstepRrt::makeMotion(int parent, const Footstep& support, int action, bool lift_off_free) const {
  const Motion& from = tree_[static_cast<size_t>(parent)];
  Motion m;
  m.support = support;
  m.parent = parent;
  m.action = action;
  m.lift_off_free = lift_off_free;
  m.mid = midpoint(from.support, support);
  m.steps = from.steps + 1;
  m.step_cost = from.step_cost + table_->stepCost(action);
  m.length = from.length + std::hypot(m.mid.x - from.mid.x, m.mid.y - from.mid.y);
  m.cost = m.step_cost + params_.length_weight * m.length;
  return m;
}

int FootstepRrt::pushMotion(Motion&& m, const Pose2D& centre) {
  tree_.push_back(std::move(m));
  const int id = static_cast<int>(tree_.size()) - 1;
  grid_.add(centre, id);
  if (cost_to_go_) by_cost_to_go_.emplace(cost_to_go_->value(centre.position()), id);
  stats_.tree_size = std::max(stats_.tree_size, tree_.size());
  return id;
}

bool FootstepRrt::closesAt(int id, const Pose2D& centre) {
  return std::hypot(centre.x - goal_->goal().x, centre.y - goal_->goal().y) <= goal_->toleranceXy() + 0.02 &&
         tryClose(id);
}

int FootstepRrt::extendCrossing(int from_index, const Pose2D& target) {
  Motion& from = tree_[static_cast<size_t>(from_index)];
  if (from.crossing_tried || !from.lift_off_free) return kFailed;
  from.crossing_tried = true;
  CrossingSteps c;
  if (!findCrossing(from.support, from.action, target, &c)) return kFailed;
  return addCrossing(from_index, c);
}

bool FootstepRrt::findCrossing(const Footstep& support, int previous, const Pose2D& target, CrossingSteps* out) {
  PhaseProfile::Scope scope(&profile_, PlannerPhase::kCrossings);
  const double sep = table_->separation();
  return crossing_.find(
      support, previous, target, [&](const Footstep& after) { return holds(after, stanceCentre(after, sep)); },
      &stats_.step_checks, out);
}

int FootstepRrt::addCrossing(int parent, const CrossingSteps& c) {
  ++stats_.crossings;
  const double sep = table_->separation();
  Motion prep = makeMotion(parent, c.beside, c.prep, false);
  prep.own_lift_off_only = true;
  const int a_id = pushMotion(std::move(prep), stanceCentre(c.beside, sep));
  const int b_id = pushMotion(makeMotion(a_id, c.over, c.lead, false), stanceCentre(c.over, sep));
  const Pose2D centre = stanceCentre(c.after, sep);
  const int id = pushMotion(makeMotion(b_id, c.after, c.trail, true), centre);
  if (have_solution_ &&
      tree_[static_cast<size_t>(id)].cost + heuristicSteps(centre) >= best_cost_ * params_.min_improvement)
    return kFailed;
  return closesAt(id, centre) ? kSolved : id;
}

ob::PlannerStatus FootstepRrt::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  goal_ = dynamic_cast<const FootstepGoal*>(pdef_->getGoal().get());
  if (!goal_) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  roots_.clear();
  while (const ob::State* st = pis_.nextStart()) roots_.push_back(stateToFootstep(st));
  if (roots_.empty() || roots_.size() != other_feet_.size() || roots_.size() != root_actions_.size())
    return ob::PlannerStatus::INVALID_START;

  start_time_ = ompl::time::now();
  profile_.start();
  rng_.setLocalSeed(params_.seed);
  stats_ = FootstepRrtStats();
  best_steps_.clear();
  have_solution_ = false;
  lower_bound_steps_ = 1e9;
  for (const Footstep& r : roots_) {
    lower_bound_steps_ = std::min(lower_bound_steps_, heuristicSteps(stanceCentre(r, table_->separation())));
  }
  // The field's own path first: on open floor and in clutter a walk down it is a plan at once.
  bool stop = false;
  if (!ptc() && walkDownField()) {
    for (double lookahead : {1.0, 0.6, 0.3}) smoothBest(lookahead);
    if (params_.improvement_time <= 0.0 || best_steps_.size() <= lower_bound_steps_) stop = true;
  }
  while (!stop) {
    const bool improved = growTree(ptc, &stop);
    if (improved && !stop) ++stats_.restarts;
  }
  profile_.switchTo(PlannerPhase::kOther);
  stats_.phase_cpu_s = profile_.seconds();
  if (!have_solution_) return ob::PlannerStatus::TIMEOUT;
  return ob::PlannerStatus::EXACT_SOLUTION;
}

}  // namespace replan
