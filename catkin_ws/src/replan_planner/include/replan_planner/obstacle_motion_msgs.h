/// @file
/// The planner's obstacle motion estimates as messages: replan_msgs/ObstacleMotions for recording and other nodes,
/// and arrows for rviz (one per moving obstacle, as long as the way it goes in one second).
#pragma once

#include <replan_msgs/ObstacleMotions.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>

#include "replan_core/environment/obstacle_motion.h"

namespace replan {

/// Every estimate of `estimator` as of `now` (s, the estimator's clock), stamped `stamp` in `frame_id`.
void obstacleMotionsToMsg(const ObstacleMotionEstimator& estimator, double now, const std::string& frame_id,
                          const ros::Time& stamp, replan_msgs::ObstacleMotions* msg);
/// Arrows from each moving obstacle's centre along its velocity (length: one second of it), after a DELETEALL.
void obstacleMotionMarkers(const replan_msgs::ObstacleMotions& motions, visualization_msgs::MarkerArray* markers);

}  // namespace replan
