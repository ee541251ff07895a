/// @file
/// The dense footstep action set: where the swing foot lands relative to the support foot, and how high it
/// swings. Thousands of actions on a grid in (x, y, θ) times a few apex heights.
///
/// Actions are stored for a LEFT swing foot (support = right foot, y > 0 towards the swing side); a right
/// swing uses the mirror image (y → −y, θ → −θ). Bounds come from the robot: the grid is cut to poses where the
/// soles keep a clearance, and the swept-volume builder keeps only actions that the gait module walks without
/// IK failure or joint-limit violation.
#pragma once

#include <string>
#include <vector>

#include "replan_core/common/pose2d.h"
#include "replan_core/model/robot_config.h"

namespace replan {

struct FootstepAction {
  Pose2D landing;            ///< swing sole centre in the support sole frame, for a left swing foot
  double apex_height = 0.0;  ///< m above the floor
  int pose_index = -1;       ///< index of `landing` in ActionSet::poses(); apex levels of one pose share it
  int apex_level = -1;       ///< index into ActionSetParameters::apex_levels
};

struct ActionSetParameters {
  double x_min = -0.15, x_max = 0.24, x_step = 0.03;  ///< m, forward
  double y_min = 0.16, y_max = 0.28, y_step = 0.03;   ///< m, lateral towards the swing side (hrp2c reaches ~0.28)
  double yaw_min = -0.30, yaw_max = 0.30, yaw_step = 0.075;    ///< rad
  std::vector<double> apex_levels = {0.05, 0.10, 0.17, 0.25};  ///< m
  double sole_clearance = 0.02;                                ///< m, minimal gap between the two soles at landing
  /// The defaults scaled to a robot: ranges in proportion to its feet separation (hrp2c: 0.19 m).
  static ActionSetParameters forRobot(const RobotConfig& config);
  bool validate(std::string* error) const;
};

class ActionSet {
 public:
  ActionSet() = default;
  /// Every grid pose whose soles keep the clearance, with every apex level. No gait check yet.
  static ActionSet enumerate(const RobotConfig& config, const ActionSetParameters& params);
  /// Builds a set from explicit poses and apex levels (e.g. after the gait check, or from the cache).
  static ActionSet fromPoses(const std::vector<Pose2D>& poses, const std::vector<double>& apex_levels,
                             const std::vector<std::pair<int, int>>& actions);

  size_t size() const { return actions_.size(); }
  bool valid(int id) const { return id >= 0 && id < static_cast<int>(actions_.size()); }
  const FootstepAction& action(int id) const { return actions_[static_cast<size_t>(id)]; }
  const std::vector<FootstepAction>& actions() const { return actions_; }
  const std::vector<Pose2D>& poses() const { return poses_; }
  const std::vector<double>& apexLevels() const { return apex_levels_; }
  /// Ids of the actions landing at pose `pose_index`, one per apex level that survived.
  const std::vector<int>& actionsAtPose(int pose_index) const { return by_pose_[static_cast<size_t>(pose_index)]; }

  /// The landing pose of `action` relative to the support sole, for the given support side.
  Pose2D relativeLanding(Side support_side, int action) const;
  /// The world footstep that `action` makes from support sole `support` on side `support_side`.
  Footstep apply(const Pose2D& support, Side support_side, int action) const;
  /// The action whose landing is nearest to `relative` (a left-swing pose; metric: metres, yaw scaled by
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
};

/// True when the two sole rectangles, support at the origin and swing at `relative`, are at least `clearance`
/// apart (separating-axis test on the rectangles inflated by clearance / 2).
bool solesClear(const Pose2D& relative, double length, double width, double clearance);

}  // namespace replan
