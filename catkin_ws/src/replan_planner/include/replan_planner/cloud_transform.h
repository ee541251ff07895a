/// @file
/// Point clouds from a sensor frame into the planner's map frame through tf (ROS types: part of replan_planner).
/// The functions take a tf2::BufferCore, so that tests fill one by hand, and never wait: the planner node hands a
/// cloud whose transform has not arrived yet to a tf2_ros::MessageFilter instead of blocking its replanning.
#pragma once

#include <geometry_msgs/Transform.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>
#include <tf2/buffer_core.h>

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace replan {

/// Whether a cloud's frame can be placed in the map frame at the cloud's stamp.
enum class CloudFrameStatus {
  kOk = 0,        ///< the transform at the stamp is known
  kWait,          ///< the frame is connected to the map, but tf has not reached the stamp yet
  kEmptyFrame,    ///< header without frame_id
  kUnknownFrame,  ///< no tf path from the frame to the map frame (unknown or disconnected)
  kTooOld,        ///< the stamp is older than what tf still holds
  kBadTransform,  ///< non-finite translation or a quaternion that is not a unit one
};
const char* toString(CloudFrameStatus s);

/// A rigid transform from a tf message: finite translation, quaternion norm within kQuaternionNormTolerance of 1
/// (then normalised).
bool isometryFromMsg(const geometry_msgs::Transform& t, Eigen::Isometry3d* out, std::string* why);

/// The pose of the header's frame in `map_frame` at the header's stamp (a zero stamp: the latest transform), from
/// what `tf` holds now; never waits. The map frame itself is the identity, with or without tf.
CloudFrameStatus lookupSensorPose(const tf2::BufferCore& tf, const std::string& map_frame, const std_msgs::Header& h,
                                  Eigen::Isometry3d* map_from_sensor, std::string* why);

/// The cloud's points in the map frame: the x y z fields (pointsFromCloud), non-finite points dropped (a depth
/// camera's "no return") and counted in `non_finite`, the rest moved by `map_from_sensor`.
bool cloudPointsInMap(const sensor_msgs::PointCloud2& c, const Eigen::Isometry3d& map_from_sensor,
                      std::vector<Eigen::Vector3d>* points, size_t* non_finite, std::string* why);

}  // namespace replan
