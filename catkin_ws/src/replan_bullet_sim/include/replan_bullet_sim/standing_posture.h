/// @file
/// The posture the simulated robot starts in before any command: soles flat on the floor at the config's stance,
/// base_link at the config's waist height over the CoM, upper body at the config's posture.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "replan_core/model/robot_config.h"

namespace replan {
namespace sim {

/// Full actuated-joint posture (upper body at the config posture) and base pose of replan_core's standing
/// posture (solveStandingPosture) with the feet centre at `centre`: the same posture the controller holds.
bool standingPosture(const Robot& robot, const Pose2D& centre, Eigen::Isometry3d* base, Eigen::VectorXd* q,
                     std::string* error);

}  // namespace sim
}  // namespace replan
