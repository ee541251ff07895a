/// @file
/// The planner's obstacle motion estimates as messages: replan_msgs/ObstacleMotions for recording and other nodes,
/// and markers for rviz: an arrow per moving obstacle, as long as the way it goes in one second; for an oscillating
/// one, a translucent box over the range of its centre that the planner checks it in.
#pragma once

#include <replan_msgs/ObstacleMotions.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>

#include "replan_core/environment/obstacle_motion.h"

namespace replan {

/// Every estimate of `estimator` as of `now` (s, the estimator's clock), stamped `stamp` in `frame_id`.
void obstacleMotionsToMsg(const ObstacleMotionEstimator& estimator, double now, const std::string& frame_id,
                          const ros::Time& stamp, replan_msgs::ObstacleMotions* msg);
/// After a DELETEALL: arrows from each moving obstacle's centre along its velocity (length: one second of it), in
/// namespace "obstacle_motion"; for each oscillating one a box over its envelope (its centre's range), in
/// "obstacle_envelope".
void obstacleMotionMarkers(const replan_msgs::ObstacleMotions& motions, visualization_msgs::MarkerArray* markers);

}  // namespace replan
