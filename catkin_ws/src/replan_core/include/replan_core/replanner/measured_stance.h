/// @file
/// The stance the robot really stands on (its soles' measured poses, e.g. from tf) against the replanner's model of
/// it (the plan's footsteps). The robot drifts from its plan (its feet slip, its tracking is not perfect); the
/// replanner re-anchors its model on the measured stance when it plans from rest. ROS-free.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "replan_core/common/parameter_table.h"
#include "replan_core/common/pose2d.h"

namespace replan {

/// Bounds of a believable measurement of a robot standing on the floor.
struct MeasuredStanceParameters {
  double max_sole_height = 0.03;  ///< m, a sole higher above the floor (z = 0) is not standing on it, [0.001, 1]
  double max_sole_tilt = 0.15;    ///< rad, a sole tilted more than this is not flat on the floor, [0.001, 1.5]
  bool validate(std::string* error) const;
  /// Name, range, unit and meaning of every field (the planner node reads them as ~measured_<name>).
  static const ParameterTable<MeasuredStanceParameters>& parameterTable();
};

enum class MeasuredStanceStatus {
  kOk,
  kNonFinite,    ///< a position or rotation is not finite
  kNotRotation,  ///< a rotation is not orthonormal (a quaternion that was not of unit norm)
  kOffTheFloor,  ///< a sole is above the floor by more than max_sole_height
  kTilted,       ///< a sole is not flat on the floor
  kFeetSwapped,  ///< the left sole is not on the left of the right one
};
const char* toString(MeasuredStanceStatus s);

/// The stance on the floor from the soles' poses in the world frame (sole frame: x forward, z out of the sole, origin
/// at the sole centre, as Footstep::pose): each sole's centre and the heading of its x axis. Checks that both feet
/// stand flat on the floor, left of right; otherwise returns why, and leaves `left`, `right` unchanged.
MeasuredStanceStatus stanceFromSoles(const Eigen::Isometry3d& left_sole, const Eigen::Isometry3d& right_sole,
                                     const MeasuredStanceParameters& params, Footstep* left, Footstep* right,
                                     std::string* why);

/// How far a measured stance is from the model's.
struct StanceOffset {
  double xy = 0.0;   ///< m, between the feet centres
  double yaw = 0.0;  ///< rad, |heading difference| of the feet centres
  /// m, the largest distance between a measured sole and the model's sole moved onto the measured feet centre
  /// (reanchoredStance): how much the measured feet disagree with the model's placement of one foot to the other.
  double feet_mismatch = 0.0;
};
StanceOffset stanceOffset(const Footstep& model_left, const Footstep& model_right, const Footstep& measured_left,
                          const Footstep& measured_right);

/// The model's stance moved rigidly onto the measured feet centre. The feet keep the placement relative to each other
/// that the controller's joints hold (so the standing posture, and with it the joints of a walk that starts there,
/// do not change), in the place where the robot really stands.
void reanchoredStance(const Footstep& model_left, const Footstep& model_right, const Footstep& measured_left,
                      const Footstep& measured_right, Footstep* left, Footstep* right);

}  // namespace replan
