#include "replan_core/crossing/crossing_search.h"

#include <algorithm>
#include <cmath>

#include "replan_core/crossing/crossing_rules.h"

namespace replan {

namespace {
// m: a crossing is tried only towards a target at least this far ahead of the support foot (a lead lands about 0.4 m
// ahead), and within 45 degrees of straight ahead.
constexpr double kCrossingMinAhead = 0.3;
// Leads per prep, and trails per lead, that find() checks (nearest the target first).
constexpr int kCrossingLeadsTried = 3;
constexpr int kCrossingTrailsTried = 2;
}  // namespace

CrossingSearch::CrossingSearch(std::shared_ptr<const StepChecker> checker, std::shared_ptr<const ActionTable> table)
    : checker_(std::move(checker)), table_(std::move(table)), rules_(checker_->crossingRules()) {}

bool CrossingSearch::ownLiftOffFollows(int action) const {
  // Only a checker with crossing rules has actions that own their lift-off.
  for (int a : table_->ownLiftOffActions())
    if (rules_->follows(action, a)) return true;
  return false;
}

bool CrossingSearch::find(const Footstep& support, int previous, const Pose2D& target,
                          const std::function<bool(const Footstep&)>& held, int64_t* step_checks, CrossingSteps* out) {
  if (table_->ownLiftOffActions().empty() || !ownLiftOffFollows(previous)) return false;
  // A crossing goes straight ahead of the support foot, about two sole lengths.
  const Pose2D ahead = support.pose.relative(target);
  if (ahead.x < kCrossingMinAhead || std::abs(ahead.y) > ahead.x) return false;
  // Own-lift-off actions that may follow here are the preps; the leads and trails after them, the one landing
  // nearest the target first.
  for (int prep : table_->ownLiftOffActions()) {
    if (!rules_->follows(previous, prep)) continue;
    ++*step_checks;
    if (!checker_->checkStep(support, previous, prep).valid()) continue;
    const Footstep beside = checker_->landing(support, prep);
    // A few of each: this runs at every long straight landing whose lift-off collides, near walls as near bars, and
    // the leads and trails of one crossing mostly pass or fail together.
    rankFollowers(beside, prep, target, table_->ownLiftOffActions(), kCrossingLeadsTried, &leads_);
    for (const auto& lead : leads_) {
      ++*step_checks;
      if (!checker_->checkStep(beside, prep, lead.second).valid()) continue;
      const Footstep over = checker_->landing(beside, lead.second);
      rankFollowers(over, lead.second, target, table_->crossingActions(), kCrossingTrailsTried, &trails_);
      for (const auto& trail : trails_) {
        const int t = trail.second;
        ++*step_checks;
        if (!checker_->checkStep(over, lead.second, t).valid()) continue;
        const Footstep after = checker_->landing(over, t);
        if (held(after)) continue;
        ++*step_checks;
        if (!checker_->checkLiftOff(after, t).valid()) continue;  // regular steps must leave the trail's landing
        *out = {beside, over, after, prep, lead.second, t};
        return true;
      }
    }
  }
  return false;
}

void CrossingSearch::rankFollowers(const Footstep& from, int previous, const Pose2D& target,
                                   const std::vector<int>& candidates, size_t keep,
                                   std::vector<std::pair<double, int>>* out) const {
  const Pose2D rel = from.pose.relative(target);
  out->clear();
  for (int a : candidates) {
    if (!rules_->follows(previous, a)) continue;
    const Pose2D& c = table_->relativeCentre(from.side, a);
    out->emplace_back(std::hypot(c.x - rel.x, c.y - rel.y), a);
  }
  std::sort(out->begin(), out->end());
  if (out->size() > keep) out->resize(keep);
}

}  // namespace replan
