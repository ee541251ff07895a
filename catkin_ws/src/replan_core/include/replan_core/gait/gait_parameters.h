/// @file
/// Timing and shape parameters of the walking pattern generator: defaults in one place, ranges validated.
#pragma once

#include <string>

#include "replan_core/model/robot_config.h"

namespace replan {

struct GaitParameters {
  double dt = 0.005;                     ///< s, sample period (the controller period)
  double single_support = 0.70;          ///< s, swing duration
  double double_support = 0.10;          ///< s, between two swings
  double initial_double_support = 0.60;  ///< s, shifting the CoM before the first lift-off
  double final_settle = 1.20;            ///< s, double support after the last step, CoM settling at rest
  double preview_horizon = 1.60;         ///< s, Kajita preview window (>= 1.6)
  double com_height = 0.0;               ///< m above the soles; 0 = derived from the robot's standing posture
  double default_apex_height = 0.05;     ///< m, swing apex when a step does not say
  double max_apex_height = 0.30;         ///< m
  /// m; a swing with a higher apex lasts single_support·apex / slow_swing_apex, so that a 0.25 m
  /// step-over keeps the joint speeds of a normal step (within the URDF velocity limits). 0 disables.
  double slow_swing_apex = 0.125;
  /// m; a step with a higher apex steps over an obstacle. When its foot starts at most kMaxLiftBehindStance
  /// (walk_timeline.h) behind the stance foot, the foot rises vertically, traverses at height and descends
  /// vertically (SwingShape::kLiftTraverseLower), its swing lasts at least obstacle_single_support, the double
  /// supports before and after it at least obstacle_double_support, and the waist is lowered around it. A
  /// trailing foot further behind keeps the normal swing. 0 disables.
  double obstacle_apex = 0.10;
  double obstacle_single_support = 1.20;  ///< s, least swing duration of an obstacle step
  double obstacle_double_support = 0.30;  ///< s, least double support before and after an obstacle step
  /// m; the waist is lowered by this around obstacle steps (a long step needs the reach), smoothly over
  /// obstacle_waist_ramp before lift-off and after touch-down. 0: never lowered.
  double obstacle_waist_drop = 0.08;
  double obstacle_waist_ramp = 0.60;  ///< s
  /// rad; toe-down pitch of the sole of an obstacle step whose foot starts far behind the stance foot (the
  /// trailing foot following over an obstacle), pivoting about the toe edge: scaled from 0 at
  /// kMaxLiftBehindStance behind to this at kToePitchFullBehind behind (walk_timeline.h). 0: soles stay flat.
  double obstacle_toe_pitch = 0.60;
  /// A swing whose joints would move faster than their URDF velocity limits is stretched in time, by up to this
  /// factor, until none does (1: never; such a step is refused). The same step moves its joints at different speeds
  /// in different walks (the CoM comes in at another speed after a start from rest, a turn or a long step), so a
  /// step that the swept-volume builder walked at the limit can exceed it in a planned walk by a few percent.
  double max_swing_slowdown = 1.25;
  /// The largest stance-leg joint torque a walk may plan, as a fraction of the joint's URDF effort limit: forRobot
  /// stretches single_support and double_support by one factor (whole dt cycles, at most max_effort_slowdown) until
  /// a nominal walk (straight steps of the action set's longest forward step) plans its stance-leg torques, by
  /// point-mass inverse dynamics (stanceEffortPeak, multibody_zmp.h), within this. The rest of the limit is the
  /// servos' headroom for what the plan leaves out: touch-down impacts, tracking errors, the links' rotational
  /// inertia. 0: the timing is taken as configured.
  double max_stance_effort = 0.70;
  double max_effort_slowdown = 2.0;  ///< largest factor forRobot stretches the timing by for max_stance_effort
  /// Use the closed-form leg IK when the leg has the HRP-2 geometry (the generic Newton solver otherwise, and as
  /// its fallback). Tests and benchmarks turn it off to exercise the generic solver.
  bool closed_form_ik = true;

  /// Defaults suited to `robot`, with the robot config's `gait:` overrides applied, then the timing stretched for
  /// max_stance_effort. Unknown override keys, out-of-range values and a nominal walk the generator refuses fail with
  /// a reason.
  static bool forRobot(const Robot& robot, GaitParameters* out, std::string* error);
  /// Checks every range; the error names the parameter.
  bool validate(std::string* error) const;
};

}  // namespace replan
