/// @file
/// The crossing family's contexts in the swept-volume builder (swept_volume/volume_contexts.h). A prep follows a
/// regular step inside the crossing rule's box and is followed by a lead; a lead follows a prep and is followed by a
/// trail; a trail follows a lead and is followed by forward regular steps; a regular pose inside the box may be
/// followed by a prep (its down volume covers that). The prep and the lead carry their whole swing (their volume owns
/// the lift-off, action_set.h).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "replan_core/swept_volume/volume_contexts.h"

namespace replan {

/// The corner poses of the crossing family's contexts; empty when the set has no complete family.
struct CrossingCorners {
  std::vector<Pose2D> lead_from;                       ///< the extreme prep poses: a lead's previous landing
  std::vector<std::vector<Pose2D>> lead_from_extra;    ///< as FamilyContexts::previous_extra, for lead_from
  std::vector<Pose2D> prep_from;                       ///< corners of the box a prep's previous landing lies in
  std::vector<std::vector<Pose2D>> prep_from_extra;    ///< as FamilyContexts::previous_extra, for prep_from
  std::vector<std::pair<Pose2D, double>> prep;         ///< the extreme prep poses with their apex
  std::vector<std::pair<Pose2D, double>> after_trail;  ///< as next, over the regular poses that may follow a trail
  std::vector<std::pair<Pose2D, double>> lead;   ///< 8 lead poses x alternately the lowest and highest crossing apex
  std::vector<std::pair<Pose2D, double>> trail;  ///< likewise for the trail poses
  std::vector<Pose2D> lead_previous;             ///< the lead corners' poses: a trail's previous landing
  std::vector<std::vector<Pose2D>> no_extra;     ///< per apex level, none: a trail follows the lead corners only
};

/// The crossing family's corners in `cand` (nothing when one of its three pose families is missing); `regular` are
/// the set's regular poses, `stance` the standing stance (standingStance()). False with *error when no regular pose
/// may follow a trail.
bool chooseCrossingCorners(const ActionSet& cand, const MotionSource& motion, const std::vector<Pose2D>& regular,
                           const Pose2D& stance, CrossingCorners* out, std::string* error);

/// The contexts of a pose of family `kind`: a crossing family's from `c`, a regular one's `regular` with the preps as
/// extra next steps when `landing` lies in the crossing rule's box.
FamilyContexts crossingContexts(const ActionSet& cand, ActionKind kind, const Pose2D& landing, const CrossingCorners& c,
                                FamilyContexts regular);

}  // namespace replan
