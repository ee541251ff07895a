/// @file
/// The contexts a landing pose's swept volumes cover (swept_volume_builder.h): which previous and next steps the
/// context walks (p, x@h, n) take for each family of the action set, and the corner poses they are chosen from.
/// Shared by the builder and the crossing module's contexts (crossing/crossing_contexts.h).
#pragma once

#include <utility>
#include <vector>

#include "replan_core/action_set/action_set.h"
#include "replan_core/swept_volume/swept_volume_builder.h"

namespace replan {

/// The contexts of one family's actions (action_set.h): what may come before and after them.
struct FamilyContexts {
  const std::vector<Pose2D>* previous = nullptr;                          ///< corner previous steps p
  const std::vector<std::vector<Pose2D>>* previous_extra = nullptr;       ///< per apex level of x
  const std::vector<std::pair<Pose2D, double>>* previous_apex = nullptr;  ///< when set: p's own apex (parallel)
  const std::vector<std::pair<Pose2D, double>>* next = nullptr;           ///< corner next steps n
  /// More next steps, covered by the down volume only (a lead action after x uses its own volume, not up(x)).
  const std::vector<std::pair<Pose2D, double>>* extra_next = nullptr;
  bool whole_swing = false;     ///< the down volume starts at lift-off (a lead action), not at the apex
  bool from_rest = true;        ///< x can be a walk's first step
  bool crossing_first = false;  ///< the context walks start with a step in place, not with x at a low apex
  /// > 0: a refused context is retried with the next step at this apex instead of pulled towards the stance (after a
  /// lead: the trailing stride is the lead's, and the gait swings it at the lower crossing apex within the joints'
  /// speed limits where it cannot at the higher one).
  double next_fallback_apex = -1.0;
};

/// The mirror image of a left-swing pose (a right swing's).
inline Pose2D mirrorPose(const Pose2D& p) { return {p.x, -p.y, -p.yaw}; }
/// The pose a fraction `f` of the way from `a` to `b` (yaw linearly, not wrapped).
inline Pose2D lerpPose(const Pose2D& a, const Pose2D& b, double f) {
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.yaw + f * (b.yaw - a.yaw)};
}
/// The right sole relative to the left one when standing: the stance every walk starts from.
Pose2D standingStance(const MotionSource& motion);
/// For each of the 8 octants of the normalized x/y/θ range of `poses`, the pose indices ordered from the most
/// extreme in that octant.
std::vector<std::vector<int>> octantOrder(const std::vector<Pose2D>& poses);
/// Where x's motion switches along the segment from the stance to each of `corners` as previous step: bisection to
/// 1e-4 of the segment, both sides kept; per apex level.
std::vector<std::vector<Pose2D>> switchPoses(const ActionSet& cand, const MotionSource& motion, const Pose2D& stance,
                                             const std::vector<Pose2D>& corners);

}  // namespace replan
