// Message conversions of the simulator node (ROS side only).
#pragma once

#include <geometry_msgs/Point.h>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <geometry_msgs/Vector3.h>
#include <replan_msgs/Obstacle3D.h>

#include <Eigen/Geometry>

#include "replan_bullet_sim/sim_scene.h"

namespace replan {
namespace sim {

geometry_msgs::Pose toPoseMsg(const Eigen::Isometry3d& t);
geometry_msgs::Transform toTransformMsg(const Eigen::Isometry3d& t);
geometry_msgs::Point toPointMsg(const Eigen::Vector3d& p);
geometry_msgs::Vector3 toVectorMsg(const Eigen::Vector3d& v);
/// Shape, size and mesh of an obstacle; the pose is the caller's.
replan_msgs::Obstacle3D toObstacleMsg(const SceneObstacle& o, const Eigen::Isometry3d& pose);

}  // namespace sim
}  // namespace replan
