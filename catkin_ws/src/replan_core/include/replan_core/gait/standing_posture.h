/// @file
/// The posture a robot stands in before and after a walk: both soles flat on the floor around a centre, the base
/// upright at the config's waist height, shifted horizontally until the whole-body CoM is over the feet centre.
/// The controller holds it before its first trajectory and the simulator starts in it, so both must agree with
/// the walking pattern generator's first sample (checked by replan_control's test_standing_posture).
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "replan_core/common/pose2d.h"
#include "replan_core/model/robot_config.h"

namespace replan {

struct StandingPosture {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  ///< base_link in the world
  Vector6d legs[2];                                        ///< joint angles per Side, chain order
  Eigen::Vector3d com = Eigen::Vector3d::Zero();           ///< whole-body CoM, upper body at the config posture
};

/// Solves the standing posture with the feet centre at `centre` (soles `feet_separation` apart, at its yaw).
/// Leg IK by the gait module's LegIk; a few fixed-point rounds move the base until the CoM lies over the centre.
/// Returns false with a reason when the IK fails or the solution leaves the joint limits. Not real-time safe.
bool solveStandingPosture(const Robot& robot, const Pose2D& centre, StandingPosture* posture, std::string* error);

}  // namespace replan
