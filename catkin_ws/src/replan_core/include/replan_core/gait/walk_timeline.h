/// @file
/// The schedule of a walk on the controller's cycle timeline: when each step's double support and swing
/// happen, where each foot is, and the ZMP reference. Built for a fresh walk, or for a splice, where the steps
/// whose swing began before k0 are kept and the reference already sent is kept for as long as it still holds.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "replan_core/gait/lower_body_trajectory.h"
#include "replan_core/gait/zmp_reference.h"

namespace replan {

/// Phase durations in cycles.
struct TimelineDurations {
  int64_t single_support = 140;
  /// m; a swing with a higher apex lasts single_support·apex / slow_swing_apex, keeping the joint speeds
  /// of a high step-over about those of a normal step. 0 disables.
  double slow_swing_apex = 0.125;
  int64_t double_support = 20;
  /// m; steps with a higher apex are obstacle steps (0: none): their swing lasts at least
  /// obstacle_single_support, the double supports before and after them at least obstacle_double_support.
  double obstacle_apex = 0.10;
  int64_t obstacle_single_support = 240;
  int64_t obstacle_double_support = 60;
  /// rad; largest toe-down pitch of an obstacle step's sole whose foot starts far behind the stance foot (see
  /// toePitch()). 0: the sole stays flat.
  double obstacle_toe_pitch = 0.0;
  int64_t initial_double_support = 120;
  int64_t final_settle = 240;
  /// Starting from rest, the ZMP stays put this long before the first weight shift: the CoM has to start moving
  /// before the ZMP does (the cart-table is non-minimum-phase), and the preview needs to see the shift coming.
  int64_t initial_zmp_hold = 60;
  int64_t final_zmp_shift = 60;  ///< the ZMP moves to the feet centre over this, after the last touch-down
  int64_t rest_blend = 40;       ///< the CoM is blended onto exact rest over this, before the hold
  int64_t rest_hold = 20;        ///< last samples, exactly at rest
};

struct WalkTimeline {
  int64_t begin = 0;                ///< first sample (start index, or k0 of a splice)
  int64_t end = 0;                  ///< one past the last sample
  std::vector<Footstep> footsteps;  ///< initial stance (left, right), then the steps (LowerBodyTrajectory layout)
  std::vector<StepTiming> timing;   ///< per step
  std::vector<Pose2D> swing_start;  ///< per step: the swing foot at lift-off
  std::vector<Pose2D> support;      ///< per step: the stance foot during the swing
  int kept_steps = 0;               ///< steps taken over from the spliced trajectory
  bool closing_step = false;        ///< a step added to bring the feet together (splice with no new step)
  Pose2D feet_before_new[2];        ///< the feet on the floor when the first new step's double support begins
  int64_t zmp_copy_end = 0;         ///< for k in [begin, zmp_copy_end) the reference is the spliced trajectory's
  ZmpReference zmp;                 ///< the reference from zmp_copy_end on
  Pose2D final_feet[2];
  Eigen::Vector2d final_centre = Eigen::Vector2d::Zero();
  int64_t blend_begin = 0;  ///< CoM blend onto exact rest over [blend_begin, rest_begin)
  int64_t rest_begin = 0;   ///< samples from here on are at rest

  int numSteps() const { return static_cast<int>(timing.size()); }
};

/// Where a splice of `t` at k0 continues from: the feet once every step whose swing began before k0 has landed,
/// how many steps that is, their centre and heading, and the foot that moves next (the other one than the last
/// kept step's; left when none is kept).
struct SpliceStance {
  Pose2D feet[2];
  Pose2D centre;
  int kept_steps = 0;
  Side next = Side::kLeft;
};
SpliceStance spliceStance(const LowerBodyTrajectory& t, int64_t k0);

/// Swing duration (cycles) of a step with this apex (the slow_swing_apex rule; a lift-traverse-lower step lasts
/// at least obstacle_single_support).
int64_t swingCycles(const TimelineDurations& d, double apex_height, bool lift_traverse_lower = false);
/// `cycles` stretched by `scale` (>= 1; below 1, or NaN, it is taken as 1), rounded up.
int64_t scaledCycles(int64_t cycles, double scale);
/// Whether a step with this apex steps over an obstacle (apex above obstacle_apex).
bool isObstacleStep(const TimelineDurations& d, double apex_height);
/// Whether the swing of a step lifts, traverses and lowers (SwingShape::kLiftTraverseLower): every obstacle
/// step does, wherever its foot starts (a trailing foot far behind the stance foot pitches its sole toe-down,
/// see toePitch()).
bool liftsTraversesLowers(const TimelineDurations& d, const Pose2D& stance, const Pose2D& swing_start,
                          double apex_height);
/// Whether the waist is lowered around an obstacle step: its foot starts at most kMaxLiftBehindStance behind the
/// stance foot, a leading foot that needs the reach. A trailing foot far behind gains nothing from it, and with
/// the knees bent further its ankle pitch runs into the limit.
bool lowersWaist(const TimelineDurations& d, const Pose2D& stance, const Pose2D& swing_start, double apex_height);
constexpr double kMaxLiftBehindStance = 0.05;  ///< m
/// rad; the toe-down pitch of an obstacle step's sole at the top of its lift: 0 from kMaxLiftBehindStance behind
/// the stance foot forward, growing linearly to obstacle_toe_pitch at kToePitchFullBehind behind. A trailing foot
/// lifted flat far behind the body runs the ankle pitch into its limit (hrp2c: from 0.10 m behind at a 0.20 m apex).
double toePitch(const TimelineDurations& d, const Pose2D& stance, const Pose2D& swing_start, double apex_height);
constexpr double kToePitchFullBehind = 0.25;  ///< m
/// Double support (cycles) between two steps, longer next to a lift-traverse-lower one.
int64_t doubleSupportCycles(const TimelineDurations& d, bool previous_lifts, bool next_lifts);

/// Midpoint of two sole centres.
Eigen::Vector2d feetCentre(const Pose2D& a, const Pose2D& b);

/// A fresh walk from `feet` (by Side) through `steps`, the ZMP starting at `initial_zmp`, first sample `start`.
/// The swing of steps[j] lasts swing_scale[j] times swingCycles() (rounded up; 1 where the vector is short): the
/// generator slows a swing down whose joints would otherwise move faster than their limits.
void scheduleWalk(const Pose2D feet[2], const Eigen::Vector2d& initial_zmp, const std::vector<Footstep>& steps,
                  int64_t start, const TimelineDurations& d, const std::vector<double>& swing_scale, WalkTimeline* out);

/// A splice of `current` at k0 with `new_steps`. When `new_steps` is empty and the feet are not side by side at
/// `feet_separation` after the kept steps, one closing step (apex `closing_apex`) brings the trailing foot beside
/// the other. `swing_scale` stretches the swings of the new steps (the closing step is new step 0), as in
/// scheduleWalk(); the kept steps keep their timing. Returns false with a reason when k0 is outside `current` or
/// `current` is malformed.
bool scheduleSplice(const LowerBodyTrajectory& current, int64_t k0, const std::vector<Footstep>& new_steps,
                    const TimelineDurations& d, double feet_separation, double closing_apex,
                    const std::vector<double>& swing_scale, WalkTimeline* out, std::string* error);

}  // namespace replan
