/// @file
/// The rest posture the controller holds before its first trajectory: the robot standing on both feet.
#pragma once

#include <string>

#include "replan_control/control_sample.h"
#include "replan_core/common/pose2d.h"
#include "replan_core/model/robot_config.h"

namespace replan {
namespace control {

/// Both soles flat on the floor, `feet_separation` apart around `centre`; the base upright at the config's
/// standing waist height, shifted horizontally until the CoM is over the feet centre. Leg joints by damped
/// least squares IK. Not real-time safe. Returns false with a reason when IK fails or leaves the limits.
bool standingSample(const Robot& robot, const Pose2D& centre, ControlSample* sample, std::string* error);

/// Damped least-squares IK of one leg: joints that put the sole at `target` (base frame), starting from
/// `q` (in/out). Returns the final position/orientation residual (the larger, m or rad).
double solveLegIk(const LegChain& leg, const Eigen::Isometry3d& target, Vector6d* q);

}  // namespace control
}  // namespace replan
