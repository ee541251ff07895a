/// @file
/// geometry_msgs <-> Eigen and the core's poses, shared by every node. Conversions to messages copy; the one from a
/// message that the core relies on (poseFromMsg) validates and says why it rejects.
#pragma once

#include <geometry_msgs/Point.h>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/Transform.h>
#include <geometry_msgs/Vector3.h>

#include <Eigen/Geometry>
#include <string>

#include "replan_core/environment/obstacle_shape.h"

namespace replan {

geometry_msgs::Point toPointMsg(const Eigen::Vector3d& p);
geometry_msgs::Vector3 toVectorMsg(const Eigen::Vector3d& v);
geometry_msgs::Quaternion toQuaternionMsg(const Eigen::Quaterniond& q);
geometry_msgs::Pose toPoseMsg(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation);
geometry_msgs::Pose toPoseMsg(const Eigen::Isometry3d& t);
geometry_msgs::Transform toTransformMsg(const Eigen::Isometry3d& t);

/// Unchecked: the caller validates where the value matters.
Eigen::Vector3d fromPointMsg(const geometry_msgs::Point& p);
Eigen::Quaterniond fromQuaternionMsg(const geometry_msgs::Quaternion& q);

/// A finite pose with a unit quaternion (within kQuaternionNormTolerance), by the core's validatePose.
bool poseFromMsg(const geometry_msgs::Pose& p, ObstaclePose* out, std::string* why);

}  // namespace replan
