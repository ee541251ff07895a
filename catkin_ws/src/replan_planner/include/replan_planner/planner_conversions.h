/// @file
/// Message conversions and input validation of the planner node alone (goals, clouds, its trajectory and footsteps);
/// the ones several nodes share are replan_ros's. Every function that reads a message says why it rejects it;
/// nothing here throws.
#pragma once

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/PoseStamped.h>
#include <replan_msgs/Footsteps.h>
#include <replan_msgs/Goal.h>
#include <replan_msgs/LowerBodyTrajectory.h>
#include <sensor_msgs/PointCloud2.h>

#include <string>
#include <vector>

#include "replan_core/common/pose2d.h"
#include "replan_core/gait/lower_body_trajectory.h"

namespace replan {

/// The floor pose (x, y, yaw) of a goal; the orientation must be a finite unit quaternion about z (tilt < 0.1 rad).
bool goalFromPoseMsg(const geometry_msgs::Pose& p, Pose2D* goal, std::string* why);
bool goalFromMsg(const replan_msgs::Goal& g, Pose2D* goal, std::string* why);
/// The x y z fields of a cloud (float32); non-finite points are kept for the map to count and drop.
bool pointsFromCloud(const sensor_msgs::PointCloud2& c, std::vector<Eigen::Vector3d>* points, std::string* why);

void trajectoryToMsg(const LowerBodyTrajectory& t, uint32_t id, const std::vector<std::string>& joint_names,
                     const std::string& frame_id, const ros::Time& stamp, replan_msgs::LowerBodyTrajectory* msg);
/// Ψᴺ from the current support foot at step `from` on: the trajectory's steps, then `pending` (the planned steps
/// beyond the gait horizon).
void footstepsToMsg(const LowerBodyTrajectory& t, int from, int first_uncommitted, uint32_t id,
                    const std::string& frame_id, const ros::Time& stamp, replan_msgs::Footsteps* msg,
                    const std::vector<Footstep>& pending = {});

}  // namespace replan
