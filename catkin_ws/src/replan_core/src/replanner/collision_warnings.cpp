#include "replan_core/replanner/collision_warnings.h"

#include <algorithm>
#include <cmath>

namespace replan {

namespace {
// Landings closer than this are the same: a step carried unchanged into a new trajectory keeps its pose exactly, and
// one planned anew through the same place lands elsewhere by far more.
constexpr double kSameLanding = 1e-6;  // m and rad
}  // namespace

CollisionWarnings::Tracked* CollisionWarnings::find(const Footstep& landing) {
  for (Tracked& t : tracked_) {
    if (t.landing.side == landing.side && std::abs(t.landing.pose.x - landing.pose.x) < kSameLanding &&
        std::abs(t.landing.pose.y - landing.pose.y) < kSameLanding &&
        std::abs(wrapAngle(t.landing.pose.yaw - landing.pose.yaw)) < kSameLanding)
      return &t;
  }
  return nullptr;
}

void CollisionWarnings::found(const Footstep& landing, int64_t k_now, int64_t k_collision) {
  if (Tracked* t = find(landing)) {
    t->k_collision = k_collision;
    return;
  }
  if (tracked_.size() >= kCapacity) tracked_.erase(tracked_.begin());
  tracked_.push_back({landing, k_now, k_collision, false});
}

std::optional<int64_t> CollisionWarnings::answered(const Footstep& landing) {
  Tracked* t = find(landing);
  if (!t || t->answered) return std::nullopt;
  t->answered = true;
  return t->k_collision - t->k_first;
}

void CollisionWarnings::forgetBefore(int64_t k_now) {
  tracked_.erase(
      std::remove_if(tracked_.begin(), tracked_.end(), [k_now](const Tracked& t) { return t.k_collision < k_now; }),
      tracked_.end());
}

}  // namespace replan
