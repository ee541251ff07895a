#include "replan_core/planner/footstep_control_sampler.h"

#include <algorithm>
#include <cmath>

#include "replan_core/crossing/crossing_rules.h"
#include "replan_core/planner/footstep_state_space.h"

namespace replan {

namespace {
// m of ranking distance per m of swing apex: the next apex level (5 to 8 cm higher) ranks behind landings 3 to 4 cm
// further from the target.
constexpr double kApexWeight = 0.5;
// Heads of the ranking up to this size are kept sorted while ranking; longer ones come off a heap.
constexpr int kInsertionHead = 16;
}  // namespace

FootstepControlSampler::FootstepControlSampler(const ompl::control::SpaceInformation* si,
                                               std::shared_ptr<const StepChecker> checker,
                                               std::shared_ptr<const ActionTable> table, double yaw_weight,
                                               int checks_per_extension, double crossing_rank_penalty)
    : ompl::control::DirectedControlSampler(si),
      checker_(std::move(checker)),
      table_(std::move(table)),
      yaw_weight_(yaw_weight),
      checks_per_extension_(checks_per_extension),
      crossing_rank_penalty_(crossing_rank_penalty) {
  ranked_.reserve(table_->size());
  head_.reserve(std::max(checks_per_extension, 0));
}

int FootstepControlSampler::bestValidAction(const Footstep& source, int previous_action, const Pose2D& target_centre,
                                            std::vector<bool>* used, StepValidity* last_failure, bool lift_off_free,
                                            bool own_lift_off_only, const std::function<bool(int)>& landing_ok) {
  PhaseProfile::Scope ranking(profile_, PlannerPhase::kRanking);
  // Rank in the support foot's frame: the table holds each action's stance centre there.
  const Pose2D t = source.pose.relative(target_centre);
  const int n = table_->size();
  // Only the head of the ranking is ever checked: the first checks_per_extension entries in (distance, action)
  // order. A short head is kept sorted while ranking (most actions lose to its last entry at once, no sort of the
  // rest); a long one comes off a min-heap. Both give the order of a full sort.
  const bool short_head = checks_per_extension_ <= kInsertionHead;
  ranked_.clear();
  head_.clear();
  const bool after_crossing = previous_action >= 0 && previous_action < n && table_->isCrossing(previous_action);
  for (int a = 0; a < n; ++a) {
    if (used && !used->empty() && (*used)[a]) continue;
    if (own_lift_off_only && !table_->ownsLiftOff(a)) continue;
    // Regular after regular always follows: the pairing rule is asked only where a crossing action is involved (and
    // then the checker has crossing rules).
    if ((after_crossing || table_->isCrossing(a)) && !checker_->crossingRules()->follows(previous_action, a)) continue;
    const Pose2D& c = table_->relativeCentre(source.side, a);
    // Higher swings rank behind the neighbouring landings: otherwise the apex variants of one landing, which mostly
    // fail together (an obstacle on the landing), would take all the checks of an extension.
    // sqrt, not std::hypot: this loop runs over the whole action set at every extension, and hypot's overflow care
    // made it the planner's largest single cost.
    const double dx = c.x - t.x, dy = c.y - t.y;
    const std::pair<double, int> r(std::sqrt(dx * dx + dy * dy) + yaw_weight_ * std::abs(wrapAngle(c.yaw - t.yaw)) +
                                       kApexWeight * table_->apex(a) +
                                       (table_->isCrossing(a) ? crossing_rank_penalty_ : 0.0),
                                   a);
    if (!short_head) {
      ranked_.push_back(r);
    } else if (static_cast<int>(head_.size()) < checks_per_extension_) {
      head_.insert(std::upper_bound(head_.begin(), head_.end(), r), r);
    } else if (r < head_.back()) {
      head_.pop_back();
      head_.insert(std::upper_bound(head_.begin(), head_.end(), r), r);
    }
  }
  if (!short_head) {
    auto greater = [](const std::pair<double, int>& x, const std::pair<double, int>& y) { return x > y; };
    std::make_heap(ranked_.begin(), ranked_.end(), greater);
    for (auto end = ranked_.end(); end != ranked_.begin() && static_cast<int>(head_.size()) < checks_per_extension_;
         --end) {
      std::pop_heap(ranked_.begin(), end, greater);
      head_.push_back(*(end - 1));
    }
  }
  for (const auto& r : head_) {
    const int a = r.second;
    ++checks_;
    StepValidity c;
    {
      PhaseProfile::Scope checking(profile_, PlannerPhase::kStepChecks);
      c = lift_off_free ? checker_->checkStepAfterLiftOff(source, previous_action, a)
                        : checker_->checkStep(source, previous_action, a);
    }
    if (used) {
      if (used->empty()) used->assign(n, false);
      (*used)[a] = true;  // taken now, or invalid: never again from this source
    }
    if (c.valid() && (!landing_ok || landing_ok(a))) return a;
    if (!c.valid() && last_failure) *last_failure = c;
  }
  return -1;
}

unsigned int FootstepControlSampler::sampleTo(ompl::control::Control* control, const ompl::base::State* source,
                                              ompl::base::State* dest) {
  return sampleFrom(control, -1, source, dest);
}

unsigned int FootstepControlSampler::sampleTo(ompl::control::Control* control, const ompl::control::Control* previous,
                                              const ompl::base::State* source, ompl::base::State* dest) {
  return sampleFrom(control, previous ? controlToAction(previous) : -1, source, dest);
}

unsigned int FootstepControlSampler::sampleFrom(ompl::control::Control* control, int previous_action,
                                                const ompl::base::State* source, ompl::base::State* dest) {
  const Footstep from = stateToFootstep(source);
  const Footstep target = stateToFootstep(dest);
  if (previous_action < 0) {
    Footstep other;
    other.side = otherSide(from.side);
    other.pose = from.pose.compose(Pose2D(0.0, sideSign(other.side) * table_->separation(), 0.0));
    previous_action = checker_->stanceAction(from, other);
  }
  const int a = bestValidAction(from, previous_action, stanceCentre(target, table_->separation()), nullptr, nullptr);
  if (a < 0) return 0;
  actionToControl(a, control);
  footstepToState(checker_->landing(from, a), dest);
  return 1;
}

}  // namespace replan
