/// @file
/// The posture the simulated robot starts in before any command: soles flat on the floor at the config's stance,
/// base_link at the config's waist height, upper body at the config's posture (leg IK by damped Newton).
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "replan_core/model/robot_config.h"

namespace replan {
namespace sim {

/// Leg joints putting the sole at `sole_in_base` (base frame), from the middle of the joint limits. False if the
/// residual stays above 1e-6 m / rad or the solution leaves the limits.
bool solveLegIk(const LegChain& leg, const Eigen::Isometry3d& sole_in_base, Vector6d* q, std::string* error);

/// Full actuated-joint posture and base pose for standing with the feet centre at `centre`.
bool standingPosture(const Robot& robot, const Pose2D& centre, Eigen::Isometry3d* base, Eigen::VectorXd* q,
                     std::string* error);

}  // namespace sim
}  // namespace replan
