/// @file
/// The dense footstep action set: where the swing foot lands relative to the support foot, and how high it
/// swings. Thousands of actions on a grid in (x, y, θ) times a few apex heights.
///
/// Actions are stored for a LEFT swing foot (support = right foot, y > 0 towards the swing side); a right
/// swing uses the mirror image (y → −y, θ → −θ). Bounds come from the robot: the grid is cut to poses where the
/// soles keep a clearance, and the swept-volume builder keeps only actions that the gait module walks without
/// IK failure or joint-limit violation.
///
/// Besides the grid ("regular" actions) the set holds a sparse crossing family (crossing/crossing_family.h) for
/// stepping over a bar: the regular landings stop at about one sole length ahead, so no regular step puts the swing
/// sole beyond a bar in front of the support toe. A crossing is three actions:
/// - a prep action brings the swing foot from behind to parallel beside the support foot, after a regular forward
///   step (the previous action's landing within CrossingRule's box);
/// - a lead action then lands the other foot far ahead (about 1.5 sole lengths) at a high apex;
/// - a trail action then brings the first foot from behind to beside it, at a high apex.
/// Each follows only the one before it, and forward regular steps follow a trail (ActionSet::canFollow). The prep and
/// lead actions own their lift-off: their volume holds their whole swing, from the one context the pairing rule leaves,
/// so their check does not use the stance's lift-off half (the union over every regular step, which reaches the
/// bar). That union would also put the feet side by side right behind a bar out of reach of a regular step.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "replan_core/common/pose2d.h"
#include "replan_core/model/robot_config.h"

namespace replan {

/// Which family an action belongs to (see the file comment).
enum class ActionKind : int32_t { kRegular = 0, kCrossingLead = 1, kCrossingTrail = 2, kCrossingPrep = 3 };
const char* toString(ActionKind k);

/// Where the previous (regular) action must have landed (left-swing form) for a crossing prep action to follow it.
struct CrossingRule {
  double from_x_min = 0.0, from_x_max = 0.0;  ///< m, x of the previous landing
  double y_min = 0.0, y_max = 0.0;            ///< m
  double yaw_max = 0.0;                       ///< rad, |yaw| at most this
  /// m, a regular step after a trail lands at least this far forward: the trail's lift-off volume then covers only
  /// steps that leave the bar behind (a step back would lift the heel towards it)
  double after_trail_x_min = 0.0;
  bool contains(const Pose2D& landing) const;
};

struct FootstepAction {
  Pose2D landing;            ///< swing sole centre in the support sole frame, for a left swing foot
  double apex_height = 0.0;  ///< m above the floor
  int pose_index = -1;       ///< index of `landing` in ActionSet::poses(); apex levels of one pose share it
  int apex_level = -1;       ///< index into ActionSetParameters::apex_levels
  ActionKind kind = ActionKind::kRegular;
};

struct ActionSetParameters {
  /// m, hrp2c's, which the defaults below are for: forRobot scales them by a robot's feet separation.
  static constexpr double kReferenceFeetSeparation = 0.19;
  static constexpr double kReferenceSoleLength = 0.24;  ///< m, hrp2c's sole, which the leads' gap is measured from
  double x_min = -0.15, x_max = 0.24, x_step = 0.03;    ///< m, forward
  double y_min = 0.16, y_max = 0.28, y_step = 0.03;     ///< m, lateral towards the swing side (hrp2c reaches ~0.28)
  double yaw_min = -0.30, yaw_max = 0.30, yaw_step = 0.075;    ///< rad
  std::vector<double> apex_levels = {0.05, 0.10, 0.17, 0.25};  ///< m
  double sole_clearance = 0.02;                                ///< m, minimal gap between the two soles at landing
  // ---- the crossing family (hrp2c values; scaled like the grid) ----
  bool crossing = true;  ///< enumerate the crossing family
  /// m, lead landings forward: past a 5 cm bar (8 cm of 2 cm map cells) with the volumes' margins on both sides
  /// (0.39 m leaves a 15 cm gap between the soles), within what the gait walks from beside (0.39 m at apexes from
  /// 0.12 m; the bound of its obstacle steps)
  double cross_x_min = 0.33, cross_x_max = 0.39, cross_x_step = 0.03;
  /// m, trail landings forward: beside the lead foot or 3 cm ahead, so that the trailing heel too comes down clear
  /// of the bar. The trailing foot swings from as far behind as the lead landed: after a 0.39 m lead the gait walks
  /// that at the 0.17 m apex, not at 0.25 m (knee speed 6.04 rad/s, limit 6.0).
  double trail_x_min = 0.0, trail_x_max = 0.03;
  double cross_y_min = 0.16, cross_y_max = 0.22, cross_y_step = 0.03;  ///< m, both families, and the lead's box
  double cross_yaw_max = 0.075, cross_yaw_step = 0.075;                ///< rad, both families
  /// m, CrossingRule::from_x_min (from_x_max is x_max): a prep follows a long forward step, so that its swing foot
  /// comes from behind and never reaches past the support toe towards the bar. Long steps only also keep the planner
  /// from trying crossings after every short step near a wall (CrossingSearch::find).
  double approach_x_min = 0.18;
  /// rad, CrossingRule::yaw_max: straight (a turned approach swings the prep's start about the support).
  double approach_yaw_max = 0.0;
  double after_trail_x_min = 0.0;  ///< m, CrossingRule::after_trail_x_min
  /// m, prep landings forward of beside the support, 0 .. prep_x_max: regular steps put the soles on a 3 cm grid, and
  /// the lead has a window of about 2 cm for its support; prep offsets on a finer grid put one stance in it. Never
  /// behind: the lead's swing foot would start closer to the bar.
  double prep_x_max = 0.015, prep_x_step = 0.015;
  double cross_apex_min = 0.15;  ///< m, crossing actions take the apex levels from this one up
  /// The robot config's `action_set` overrides that forRobot could not apply (unknown name, or a list where a number
  /// belongs), as "name: reason"; validate() refuses parameters that have one.
  std::string override_error;
  /// The defaults scaled to a robot: ranges in proportion to its feet separation (hrp2c: 0.19 m), the crossing leads
  /// at hrp2c's gap between the soles (scaleCrossingParameters), then the config's `action_set` overrides by name
  /// (any scalar field above; apex_levels a list; crossing 0 or 1).
  static ActionSetParameters forRobot(const RobotConfig& config);
  /// The factor forRobot scales the ranges by: the robot's feet separation over hrp2c's (1 when it has none).
  static double robotScale(const RobotConfig& config);
  bool validate(std::string* error) const;
  /// These parameters with the regular grid's x, y and θ ranges pulled towards their middles by `fraction` of their
  /// widths at the ends that `octant` points to (as octantOrder() numbers them: bit 0 x, bit 1 y, bit 2 θ; a set bit
  /// the max end, a clear one the min end). For a robot whose legs cannot walk that octant's corners.
  ActionSetParameters pulledIn(int octant, double fraction) const;
  /// "x [min, max] m, y [min, max] m, yaw [min, max] rad" of the regular grid.
  std::string rangesText() const;
  /// The rule a prep action's previous landing obeys, from the parameters above.
  CrossingRule crossingRule() const;
};

class ActionSet {
 public:
  ActionSet() = default;
  /// Every grid pose whose soles keep the clearance, with every apex level, then (when params.crossing) the lead
  /// and trail poses with the apex levels from cross_apex_min up and the prep poses at the lowest apex. No gait check
  /// yet.
  static ActionSet enumerate(const RobotConfig& config, const ActionSetParameters& params);
  /// Builds a set from explicit poses and apex levels (e.g. after the gait check, or from the cache). `pose_kinds`
  /// (parallel to `poses`; empty: all regular) and `rule` describe the crossing family.
  static ActionSet fromPoses(const std::vector<Pose2D>& poses, const std::vector<double>& apex_levels,
                             const std::vector<std::pair<int, int>>& actions,
                             const std::vector<ActionKind>& pose_kinds = {}, const CrossingRule& rule = {});

  size_t size() const { return actions_.size(); }
  bool valid(int id) const { return id >= 0 && id < static_cast<int>(actions_.size()); }
  const FootstepAction& action(int id) const { return actions_[static_cast<size_t>(id)]; }
  const std::vector<FootstepAction>& actions() const { return actions_; }
  const std::vector<Pose2D>& poses() const { return poses_; }
  const std::vector<double>& apexLevels() const { return apex_levels_; }
  /// Ids of the actions landing at pose `pose_index`, one per apex level that survived.
  const std::vector<int>& actionsAtPose(int pose_index) const { return by_pose_[static_cast<size_t>(pose_index)]; }
  /// Family of each pose (all the apex levels of one pose share it).
  const std::vector<ActionKind>& poseKinds() const { return pose_kinds_; }
  const CrossingRule& crossingRule() const { return rule_; }
  ActionKind kind(int id) const { return action(id).kind; }
  bool isCrossing(int id) const { return action(id).kind != ActionKind::kRegular; }
  /// A prep or lead action: its volume holds its whole swing (file comment). Real-time safe.
  bool ownsLiftOff(int id) const {
    return action(id).kind == ActionKind::kCrossingLead || action(id).kind == ActionKind::kCrossingPrep;
  }
  /// The pairing rule of the crossing family (file comment): may `action` be taken right after `previous`?
  /// Real-time safe.
  bool canFollow(int previous, int action) const;

  /// The landing pose of `action` relative to the support sole, for the given support side.
  Pose2D relativeLanding(Side support_side, int action) const;
  /// The world footstep that `action` makes from support sole `support` on side `support_side`.
  Footstep apply(const Pose2D& support, Side support_side, int action) const;
  /// The regular action whose landing is nearest to `relative` (a left-swing pose; metric: metres, yaw scaled by
  /// 0.2 m/rad) at the apex level nearest to `apex`.
  int nearest(const Pose2D& relative, double apex) const;
  /// The action nearest to the standing stance (feet parallel at `feet_separation`), lowest apex: the
  /// "previous action" of a walk's first step.
  int standingAction(double feet_separation) const;

 private:
  void index();
  std::vector<Pose2D> poses_;
  std::vector<double> apex_levels_;
  std::vector<FootstepAction> actions_;
  std::vector<std::vector<int>> by_pose_;
  std::vector<ActionKind> pose_kinds_;
  CrossingRule rule_;
};

/// lo, lo + step, ... up to hi (within 1e-9 of a step): the values of one axis of the grid.
std::vector<double> gridValues(double lo, double hi, double step);

/// True when the two sole rectangles, support at the origin and swing at `relative`, are at least `clearance`
/// apart (separating-axis test on the rectangles inflated by clearance / 2).
bool solesClear(const Pose2D& relative, double length, double width, double clearance);

}  // namespace replan
