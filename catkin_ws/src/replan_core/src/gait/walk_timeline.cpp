#include "replan_core/gait/walk_timeline.h"

#include <algorithm>
#include <cmath>

namespace replan {
namespace {

int sideIndex(Side s) { return static_cast<int>(s); }

// Appends `steps` to the schedule: the first double support runs [ds_begin, first_swing_begin), later ones last
// doubleSupportCycles(). Step j's swing is stretched by swing_scale[j] when there is one. `feet` follows the landings.
void addSteps(WalkTimeline* tl, Pose2D feet[2], const std::vector<Footstep>& steps, int64_t ds_begin,
              int64_t first_swing_begin, const TimelineDurations& d, const std::vector<double>& swing_scale) {
  int64_t k_ds = ds_begin, k_sb = first_swing_begin;
  bool previous_lifts = false;
  for (size_t j = 0; j < steps.size(); ++j) {
    const Footstep& s = steps[j];
    const int side = sideIndex(s.side);
    const bool lifts = liftsTraversesLowers(d, feet[1 - side], feet[side], s.apex_height);
    if (j > 0) k_sb = k_ds + doubleSupportCycles(d, previous_lifts, lifts);
    previous_lifts = lifts;
    const int64_t k_se =
        k_sb + scaledCycles(swingCycles(d, s.apex_height, lifts), j < swing_scale.size() ? swing_scale[j] : 1.0);
    tl->timing.push_back({k_ds, k_sb, k_se});
    tl->swing_start.push_back(feet[side]);
    tl->support.push_back(feet[1 - side]);
    tl->footsteps.push_back(s);
    feet[side] = s.pose;
    k_ds = k_se;
  }
}

// ZMP segments of steps [first, numSteps): the double support of `first` starts at first_ds_zmp_begin from
// `from` (skipped when first_ds_zmp_begin >= its swing begin); then each swing holds the support sole centre and
// each double support moves to the next one. Returns the last support centre.
Eigen::Vector2d addStepZmp(WalkTimeline* tl, int first, int64_t first_ds_zmp_begin, Eigen::Vector2d from) {
  for (int i = first; i < tl->numSteps(); ++i) {
    const StepTiming& t = tl->timing[i];
    const Eigen::Vector2d to = tl->support[i].position();
    const int64_t ds_begin = i == first ? first_ds_zmp_begin : t.double_support_begin;
    if (ds_begin < t.swing_begin) tl->zmp.add(ds_begin, t.swing_begin, from, to);
    tl->zmp.add(t.swing_begin, t.swing_end, to, to);
    from = to;
  }
  return from;
}

// The final double support: the ZMP moves from `from` to the feet centre starting at `shift_begin`, and the walk
// ends final_settle after `settle_begin`.
void finish(WalkTimeline* tl, const Pose2D feet[2], int64_t settle_begin, int64_t shift_begin,
            const Eigen::Vector2d& from, const TimelineDurations& d) {
  tl->final_feet[0] = feet[0];
  tl->final_feet[1] = feet[1];
  tl->final_centre = feetCentre(feet[0], feet[1]);
  tl->end = settle_begin + d.final_settle;
  if (shift_begin < tl->end)
    tl->zmp.add(shift_begin, std::min(shift_begin + d.final_zmp_shift, tl->end), from, tl->final_centre);
  tl->zmp.add(tl->end, tl->end, tl->final_centre, tl->final_centre);  // holds the centre beyond the end
  tl->rest_begin = tl->end - d.rest_hold;
  tl->blend_begin = tl->rest_begin - d.rest_blend;
}

}  // namespace

SpliceStance spliceStance(const LowerBodyTrajectory& t, int64_t k0) {
  SpliceStance st;
  if (t.footsteps.size() < 2) return st;
  st.feet[0] = t.footsteps[0].pose;
  st.feet[1] = t.footsteps[1].pose;
  while (static_cast<size_t>(st.kept_steps) < t.timing.size() && t.timing[st.kept_steps].swing_begin < k0) {
    const Footstep& f = t.footsteps[st.kept_steps + 2];
    st.feet[sideIndex(f.side)] = f.pose;
    st.next = otherSide(f.side);
    ++st.kept_steps;
  }
  const Eigen::Vector2d c = feetCentre(st.feet[0], st.feet[1]);
  st.centre = Pose2D(c.x(), c.y(), wrapAngle(st.feet[0].yaw + 0.5 * wrapAngle(st.feet[1].yaw - st.feet[0].yaw)));
  return st;
}

int64_t swingCycles(const TimelineDurations& d, double apex_height, bool lift_traverse_lower) {
  int64_t n = d.single_support;
  // The foot's average vertical speed stays that of a slow_swing_apex step.
  if (d.slow_swing_apex > 0.0 && apex_height > d.slow_swing_apex)
    n = static_cast<int64_t>(std::llround(static_cast<double>(d.single_support) * apex_height / d.slow_swing_apex));
  // It moves its foot up, forward and down one after the other: it needs the time.
  if (lift_traverse_lower) n = std::max(n, d.obstacle_single_support);
  return n;
}

int64_t scaledCycles(int64_t cycles, double scale) {
  if (!(scale > 1.0)) return cycles;
  // Rounded up, so that a swing stretched to cut a joint's speed by a factor is stretched at least that much.
  return static_cast<int64_t>(std::ceil(static_cast<double>(cycles) * scale - 1e-9));
}

bool isObstacleStep(const TimelineDurations& d, double apex_height) {
  return d.obstacle_apex > 0.0 && apex_height > d.obstacle_apex;
}

bool liftsTraversesLowers(const TimelineDurations& d, const Pose2D& /*stance*/, const Pose2D& /*swing_start*/,
                          double apex_height) {
  return isObstacleStep(d, apex_height);
}

bool lowersWaist(const TimelineDurations& d, const Pose2D& stance, const Pose2D& swing_start, double apex_height) {
  return isObstacleStep(d, apex_height) && stance.relative(swing_start).x >= -kMaxLiftBehindStance;
}

double toePitch(const TimelineDurations& d, const Pose2D& stance, const Pose2D& swing_start, double apex_height) {
  if (!isObstacleStep(d, apex_height) || !(d.obstacle_toe_pitch > 0.0)) return 0.0;
  const double behind = -stance.relative(swing_start).x;
  const double f = (behind - kMaxLiftBehindStance) / (kToePitchFullBehind - kMaxLiftBehindStance);
  return d.obstacle_toe_pitch * std::clamp(f, 0.0, 1.0);
}

int64_t doubleSupportCycles(const TimelineDurations& d, bool previous_lifts, bool next_lifts) {
  return previous_lifts || next_lifts ? std::max(d.double_support, d.obstacle_double_support) : d.double_support;
}

Eigen::Vector2d feetCentre(const Pose2D& a, const Pose2D& b) { return 0.5 * (a.position() + b.position()); }

void scheduleWalk(const Pose2D feet_in[2], const Eigen::Vector2d& initial_zmp, const std::vector<Footstep>& steps,
                  int64_t start, const TimelineDurations& d, const std::vector<double>& swing_scale,
                  WalkTimeline* out) {
  WalkTimeline tl;
  tl.begin = start;
  tl.zmp_copy_end = start;
  Pose2D feet[2] = {feet_in[0], feet_in[1]};
  tl.footsteps.push_back({Side::kLeft, feet[0], 0.0});
  tl.footsteps.push_back({Side::kRight, feet[1], 0.0});
  tl.feet_before_new[0] = feet[0];
  tl.feet_before_new[1] = feet[1];
  addSteps(&tl, feet, steps, start, start + d.initial_double_support, d, swing_scale);
  const Eigen::Vector2d last = addStepZmp(&tl, 0, start + d.initial_zmp_hold, initial_zmp);
  const int64_t touchdown = tl.timing.empty() ? start : tl.timing.back().swing_end;
  finish(&tl, feet, touchdown, touchdown, last, d);
  *out = std::move(tl);
}

bool scheduleSplice(const LowerBodyTrajectory& current, int64_t k0, const std::vector<Footstep>& new_steps_in,
                    const TimelineDurations& d, double feet_separation, double closing_apex,
                    const std::vector<double>& swing_scale, WalkTimeline* out, std::string* error) {
  const size_t n_cur = current.timing.size();
  if (current.samples.empty() || current.footsteps.size() != n_cur + 2) {
    if (error) *error = "splice: the current trajectory is malformed (no samples, or footsteps and timing disagree)";
    return false;
  }
  if (!current.contains(k0)) {
    if (error)
      *error = "splice: k0 = " + std::to_string(k0) + " is outside the current trajectory [" +
               std::to_string(current.start_index) + ", " + std::to_string(current.endIndex()) + ")";
    return false;
  }
  WalkTimeline tl;
  tl.begin = k0;
  Pose2D feet[2] = {current.footsteps[0].pose, current.footsteps[1].pose};
  tl.footsteps.assign(current.footsteps.begin(), current.footsteps.begin() + 2);
  size_t m = 0;
  while (m < n_cur && current.timing[m].swing_begin < k0) {
    const Footstep& s = current.footsteps[m + 2];
    const int side = sideIndex(s.side);
    tl.timing.push_back(current.timing[m]);
    tl.swing_start.push_back(feet[side]);
    tl.support.push_back(feet[1 - side]);
    tl.footsteps.push_back(s);
    feet[side] = s.pose;
    ++m;
  }
  tl.kept_steps = static_cast<int>(m);
  tl.feet_before_new[0] = feet[0];
  tl.feet_before_new[1] = feet[1];

  std::vector<Footstep> steps = new_steps_in;
  if (steps.empty()) {
    // Bring the trailing foot beside the other one, unless they already stand side by side.
    Side trailing;
    if (m > 0) {
      trailing = otherSide(current.footsteps[m + 1].side);
    } else {
      const Pose2D mid(0.5 * (feet[0].x + feet[1].x), 0.5 * (feet[0].y + feet[1].y),
                       feet[0].yaw + 0.5 * wrapAngle(feet[1].yaw - feet[0].yaw));
      trailing = mid.relative(feet[0]).x < mid.relative(feet[1]).x ? Side::kLeft : Side::kRight;
    }
    const Pose2D& lead = feet[sideIndex(otherSide(trailing))];
    const Pose2D target = lead.compose(Pose2D(0.0, sideSign(trailing) * feet_separation, 0.0));
    const Pose2D rel = target.relative(feet[sideIndex(trailing)]);
    if (std::abs(rel.x) > 0.01 || std::abs(rel.y) > 0.01 || std::abs(rel.yaw) > 0.02) {
      steps.push_back({trailing, target, closing_apex});
      tl.closing_step = true;
    }
  }

  const bool in_swing = m > 0 && k0 < current.timing[m - 1].swing_end;
  if (in_swing) {
    // The kept swing finishes as planned; the new steps follow its touch-down.
    const int64_t touchdown = current.timing[m - 1].swing_end;
    const Eigen::Vector2d held = tl.support[m - 1].position();
    tl.zmp_copy_end = touchdown;
    const double kept_apex = current.footsteps[m + 1].apex_height;
    const bool kept_lifts = liftsTraversesLowers(d, tl.support[m - 1], tl.swing_start[m - 1], kept_apex);
    bool next_lifts = false;
    if (!steps.empty()) {
      const int side = sideIndex(steps[0].side);
      next_lifts = liftsTraversesLowers(d, feet[1 - side], feet[side], steps[0].apex_height);
    }
    addSteps(&tl, feet, steps, touchdown, touchdown + doubleSupportCycles(d, kept_lifts, next_lifts), d, swing_scale);
    const Eigen::Vector2d last = addStepZmp(&tl, static_cast<int>(m), touchdown, held);
    const int64_t settle = tl.numSteps() > static_cast<int>(m) ? tl.timing.back().swing_end : touchdown;
    finish(&tl, feet, settle, settle, last, d);
    *out = std::move(tl);
    return true;
  }

  // k0 lies in a double support: before a replaced step, or in the final settle.
  const bool replaced = m < n_cur;
  const int64_t ds_begin =
      m > 0 ? current.timing[m - 1].swing_end : (n_cur > 0 ? current.timing[0].double_support_begin : k0);
  Pose2D old_feet[2] = {feet[0], feet[1]};
  for (size_t i = m; i < n_cur; ++i) old_feet[sideIndex(current.footsteps[i + 2].side)] = current.footsteps[i + 2].pose;
  const Eigen::Vector2d old_target =
      replaced ? feet[1 - sideIndex(current.footsteps[m + 2].side)].position() : feetCentre(old_feet[0], old_feet[1]);
  const Eigen::Vector2d new_target =
      steps.empty() ? feetCentre(feet[0], feet[1]) : feet[1 - sideIndex(steps[0].side)].position();
  const bool same_target = (new_target - old_target).norm() < 1e-9;
  const Eigen::Vector2d zmp_k0 = current.at(k0).zmp.head<2>();

  if (steps.empty()) {
    if (!replaced) {  // already settling where it should: the rest of the current trajectory stands
      tl.zmp_copy_end = current.endIndex();
      finish(&tl, feet, current.endIndex() - d.final_settle, current.endIndex(), feetCentre(feet[0], feet[1]), d);
    } else {
      tl.zmp_copy_end = k0;
      finish(&tl, feet, k0, k0, zmp_k0, d);
    }
    *out = std::move(tl);
    return true;
  }
  if (replaced && same_target) {
    // The support foot does not change: keep the weight shift already under way, and its timing.
    const int64_t sb = current.timing[m].swing_begin;
    tl.zmp_copy_end = sb;
    addSteps(&tl, feet, steps, ds_begin, sb, d, swing_scale);
    const Eigen::Vector2d last = addStepZmp(&tl, static_cast<int>(m), sb, new_target);
    finish(&tl, feet, tl.timing.back().swing_end, tl.timing.back().swing_end, last, d);
  } else {
    // Another support foot. The weight is on its way to the old one and the CoM heading there: reversing at
    // once takes the ZMP out of the feet. So the shift under way finishes as planned, the ZMP stays on the old
    // support while the CoM turns round, and then moves to the new one: a start from rest, from there.
    // Walking on from the final settle is a start from rest from where the ZMP is at k0.
    const int64_t shift_from = replaced ? current.timing[m].swing_begin : k0;
    const Eigen::Vector2d from = replaced ? old_target : zmp_k0;
    tl.zmp_copy_end = shift_from;
    addSteps(&tl, feet, steps, replaced ? ds_begin : k0, shift_from + d.initial_double_support, d, swing_scale);
    const Eigen::Vector2d last = addStepZmp(&tl, static_cast<int>(m), shift_from + d.initial_zmp_hold, from);
    finish(&tl, feet, tl.timing.back().swing_end, tl.timing.back().swing_end, last, d);
  }
  *out = std::move(tl);
  return true;
}

}  // namespace replan
