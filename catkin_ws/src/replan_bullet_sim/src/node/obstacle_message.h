// The simulator's obstacle as an Obstacle3D message (the conversions shared by every node are replan_ros's).
#pragma once

#include <replan_msgs/Obstacle3D.h>

#include <Eigen/Geometry>

#include "replan_bullet_sim/sim_scene.h"

namespace replan {
namespace sim {

/// Shape, size and mesh of an obstacle; the pose is the caller's.
replan_msgs::Obstacle3D toObstacleMsg(const SceneObstacle& o, const Eigen::Isometry3d& pose);

}  // namespace sim
}  // namespace replan
