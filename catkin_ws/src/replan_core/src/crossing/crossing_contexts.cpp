#include "replan_core/crossing/crossing_contexts.h"

#include <algorithm>
#include <cmath>

namespace replan {

namespace {

// Corners without repeats: a family flat along an axis (the preps: x and yaw) has fewer distinct ones.
bool addUnique(std::vector<Pose2D>* out, const Pose2D& c) {
  for (const Pose2D& q : *out)
    if (std::abs(q.x - c.x) < 1e-9 && std::abs(q.y - c.y) < 1e-9 && std::abs(q.yaw - c.yaw) < 1e-9) return false;
  out->push_back(c);
  return true;
}

}  // namespace

bool chooseCrossingCorners(const ActionSet& cand, const MotionSource& motion, const std::vector<Pose2D>& regular,
                           const Pose2D& stance, CrossingCorners* out, std::string* error) {
  out->no_extra.assign(cand.apexLevels().size(), {});
  std::vector<Pose2D> lead_poses, trail_poses, prep_poses;
  for (size_t i = 0; i < cand.poses().size(); ++i) {
    const ActionKind k = cand.poseKinds()[i];
    if (k == ActionKind::kRegular) continue;
    (k == ActionKind::kCrossingLead   ? lead_poses
     : k == ActionKind::kCrossingPrep ? prep_poses
                                      : trail_poses)
        .push_back(cand.poses()[i]);
  }
  if (lead_poses.empty() || trail_poses.empty() || prep_poses.empty()) return true;
  const double h_lo = cand.apexLevels().front(), h_hi = cand.apexLevels().back();
  // Its apex levels, the corners of its two pose families, and the box before a lead.
  double c_lo = 1e30, c_hi = -1e30;
  for (const auto& a : cand.actions())
    if (a.kind == ActionKind::kCrossingLead || a.kind == ActionKind::kCrossingTrail) {
      c_lo = std::min(c_lo, a.apex_height);
      c_hi = std::max(c_hi, a.apex_height);
    }
  for (auto* fam : {&lead_poses, &trail_poses}) {
    auto& corners = fam == &lead_poses ? out->lead : out->trail;
    const auto fam_orders = octantOrder(*fam);
    for (size_t o = 0; o < fam_orders.size(); ++o)
      corners.emplace_back((*fam)[static_cast<size_t>(fam_orders[o].front())], o % 2 ? c_hi : c_lo);
  }
  for (const auto& order : octantOrder(prep_poses)) {
    const Pose2D& c = prep_poses[static_cast<size_t>(order.front())];
    if (addUnique(&out->lead_from, c)) out->prep.emplace_back(c, h_lo);
  }
  const CrossingRule& rule = cand.crossingRule();
  for (int o = 0; o < 8; ++o)
    addUnique(&out->prep_from, Pose2D(o & 1 ? rule.from_x_max : rule.from_x_min, o & 2 ? rule.y_max : rule.y_min,
                                      o & 4 ? rule.yaw_max : -rule.yaw_max));
  out->prep_from_extra = switchPoses(cand, motion, stance, out->prep_from);
  // After a trail: the extreme forward regular poses, at the lowest apex and (pulled towards the stance as far as the
  // gait needs, like next) the highest.
  std::vector<Pose2D> forward;
  for (const Pose2D& p : regular)
    if (p.x >= rule.after_trail_x_min - 1e-9) forward.push_back(p);
  if (forward.empty()) {
    if (error) *error = "no regular pose may follow a crossing trail (after_trail_x_min)";
    return false;
  }
  for (const auto& order : octantOrder(forward)) {
    const Pose2D& c = forward[static_cast<size_t>(order.front())];
    out->after_trail.emplace_back(c, h_lo);
    out->after_trail.emplace_back(c, h_hi);
  }
  out->lead_from_extra = switchPoses(cand, motion, stance, out->lead_from);
  for (const auto& l : out->lead) out->lead_previous.push_back(l.first);
  return true;
}

FamilyContexts crossingContexts(const ActionSet& cand, ActionKind kind, const Pose2D& landing, const CrossingCorners& c,
                                FamilyContexts fc) {
  switch (kind) {
    case ActionKind::kRegular:
      if (!c.prep.empty() && cand.crossingRule().contains(landing)) fc.extra_next = &c.prep;
      break;
    case ActionKind::kCrossingPrep:
      fc.previous = &c.prep_from;
      fc.previous_extra = &c.prep_from_extra;
      fc.next = &c.lead;
      fc.whole_swing = true;
      fc.from_rest = false;  // it follows a forward step, never the standing stance
      break;
    case ActionKind::kCrossingLead:
      fc.previous = &c.lead_from;
      fc.previous_extra = &c.lead_from_extra;
      fc.next = &c.trail;
      fc.whole_swing = true;
      fc.crossing_first = true;
      fc.next_fallback_apex = c.trail.front().second;  // the lowest crossing apex (octant 0)
      break;
    case ActionKind::kCrossingTrail:
      fc.next = &c.after_trail;
      fc.previous = &c.lead_previous;
      fc.previous_extra = &c.no_extra;
      fc.previous_apex = &c.lead;
      fc.from_rest = false;
      fc.crossing_first = true;
      break;
  }
  return fc;
}

}  // namespace replan
