/// @file
/// The rest posture the controller holds before its first trajectory: the robot standing on both feet.
#pragma once

#include <string>

#include "replan_control/control_sample.h"
#include "replan_core/common/pose2d.h"
#include "replan_core/model/robot_config.h"

namespace replan {
namespace control {

/// replan_core's standing posture (solveStandingPosture) around `centre` as a sample of the loop: at rest, both
/// feet supporting. Not real-time safe. Returns false with a reason when IK fails or leaves the limits.
bool standingSample(const Robot& robot, const Pose2D& centre, ControlSample* sample, std::string* error);

}  // namespace control
}  // namespace replan
