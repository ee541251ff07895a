/// @file
/// The warning time of the replanner's reactions (docs/DESIGN.md, "Moving obstacles"): for each collision it reacts
/// to, the time from the first update that found the collision to the collision's time. A collision is a planned
/// step found invalid (by where a moving obstacle is predicted to be while the step sweeps its volume, or by the
/// map); it is known by the step's landing, so that the same step found invalid again, in a later trajectory or at
/// a later update, is the same collision. Its time is the latest prediction's: the step's lift-off, plus the begin of
/// the swept piece that meets the obstacle when the check says it.
///
/// Times are controller cycles (the replanner's k), so that the figure needs no clock but the controller's.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "replan_core/common/pose2d.h"

namespace replan {

class CollisionWarnings {
 public:
  /// At most this many collisions are tracked at once; the oldest found is forgotten first.
  static constexpr size_t kCapacity = 32;

  /// The step landing at `landing` was found invalid by the update at cycle `k_now`, its collision predicted at cycle
  /// `k_collision`. The first such update of a collision stays its first; the collision's time is updated.
  void found(const Footstep& landing, int64_t k_now, int64_t k_collision);
  /// The replanner sent a change answering the collision at `landing`: its warning time in cycles (collision time
  /// less the cycle of the first update that found it), the first time only. Empty when the collision is not tracked
  /// or was answered before (a reaction repeated on later frames is the same reaction).
  std::optional<int64_t> answered(const Footstep& landing);
  /// Forgets the collisions whose time is before cycle `k_now`.
  void forgetBefore(int64_t k_now);
  size_t size() const { return tracked_.size(); }

 private:
  struct Tracked {
    Footstep landing;
    int64_t k_first = 0, k_collision = 0;
    bool answered = false;
  };
  Tracked* find(const Footstep& landing);
  std::vector<Tracked> tracked_;  // in the order found
};

}  // namespace replan
