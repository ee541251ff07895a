#include "replan_planner/cloud_transform.h"

#include <tf2/exceptions.h>

#include "replan_core/environment/obstacle_shape.h"
#include "replan_planner/planner_conversions.h"

namespace replan {

const char* toString(CloudFrameStatus s) {
  switch (s) {
    case CloudFrameStatus::kOk:
      return "ok";
    case CloudFrameStatus::kWait:
      return "transform not yet available";
    case CloudFrameStatus::kEmptyFrame:
      return "empty frame_id";
    case CloudFrameStatus::kUnknownFrame:
      return "unknown frame";
    case CloudFrameStatus::kTooOld:
      return "stamp older than tf's buffer";
    case CloudFrameStatus::kBadTransform:
      return "bad transform";
  }
  return "?";
}

bool isometryFromMsg(const geometry_msgs::Transform& t, Eigen::Isometry3d* out, std::string* why) {
  const ObstaclePose pose(Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z),
                          Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z));
  if (validatePose(pose, why) != MapStatus::kOk) return false;
  *out = pose.isometry();
  return true;
}

CloudFrameStatus lookupSensorPose(const tf2::BufferCore& tf, const std::string& map_frame, const std_msgs::Header& h,
                                  Eigen::Isometry3d* map_from_sensor, std::string* why) {
  // tf2 names frames without the leading slash of tf1.
  const std::string frame = !h.frame_id.empty() && h.frame_id[0] == '/' ? h.frame_id.substr(1) : h.frame_id;
  if (frame.empty()) {
    *why = "empty frame_id";
    return CloudFrameStatus::kEmptyFrame;
  }
  if (frame == map_frame) {
    *map_from_sensor = Eigen::Isometry3d::Identity();
    return CloudFrameStatus::kOk;
  }
  std::string error;
  // Time 0: any time at all. Failing that, the frame is unknown to tf or not connected to the map.
  if (!tf.canTransform(map_frame, frame, ros::Time(0), &error)) {
    *why = "no tf from '" + frame + "' to '" + map_frame + "' (" + error + ")";
    return CloudFrameStatus::kUnknownFrame;
  }
  // The latest time tf holds for the whole chain, read BEFORE the lookup at the stamp: the listener's thread adds
  // transforms meanwhile, and a latest read after a failed lookup could already cover the stamp and call a cloud
  // that only came early "too old" (seen in rviz with the depth camera in lockstep).
  ros::Time latest;
  try {
    latest = tf.lookupTransform(map_frame, frame, ros::Time(0)).header.stamp;
  } catch (const tf2::TransformException& e) {
    *why = "'" + frame + "' to '" + map_frame + "': " + e.what();
    return CloudFrameStatus::kUnknownFrame;
  }
  geometry_msgs::TransformStamped t;
  try {
    t = tf.lookupTransform(map_frame, frame, h.stamp);
  } catch (const tf2::ExtrapolationException& e) {
    if (h.stamp > latest) {
      *why = "'" + frame + "' to '" + map_frame + "' known until " + std::to_string(latest.toSec()) + " s, cloud at " +
             std::to_string(h.stamp.toSec()) + " s";
      return CloudFrameStatus::kWait;
    }
    *why = "'" + frame + "' to '" + map_frame + "' at " + std::to_string(h.stamp.toSec()) + " s: " + e.what();
    return CloudFrameStatus::kTooOld;
  } catch (const tf2::TransformException& e) {
    *why = "'" + frame + "' to '" + map_frame + "': " + e.what();
    return CloudFrameStatus::kUnknownFrame;
  }
  if (!isometryFromMsg(t.transform, map_from_sensor, &error)) {
    *why = "tf '" + frame + "' to '" + map_frame + "': " + error;
    return CloudFrameStatus::kBadTransform;
  }
  return CloudFrameStatus::kOk;
}

bool cloudPointsInMap(const sensor_msgs::PointCloud2& c, const Eigen::Isometry3d& map_from_sensor,
                      std::vector<Eigen::Vector3d>* points, size_t* non_finite, std::string* why) {
  *non_finite = 0;
  if (!map_from_sensor.matrix().allFinite()) {
    *why = "sensor pose has NaN or inf values";
    return false;
  }
  if (!pointsFromCloud(c, points, why)) return false;
  size_t kept = 0;
  for (const Eigen::Vector3d& p : *points) {
    if (!p.allFinite()) continue;
    (*points)[kept++] = map_from_sensor * p;
  }
  *non_finite = points->size() - kept;
  points->resize(kept);
  return true;
}

}  // namespace replan
