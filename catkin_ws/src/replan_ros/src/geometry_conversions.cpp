#include "replan_ros/geometry_conversions.h"

namespace replan {

geometry_msgs::Point toPointMsg(const Eigen::Vector3d& p) {
  geometry_msgs::Point m;
  m.x = p.x();
  m.y = p.y();
  m.z = p.z();
  return m;
}

geometry_msgs::Vector3 toVectorMsg(const Eigen::Vector3d& v) {
  geometry_msgs::Vector3 m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

geometry_msgs::Quaternion toQuaternionMsg(const Eigen::Quaterniond& q) {
  geometry_msgs::Quaternion m;
  m.w = q.w();
  m.x = q.x();
  m.y = q.y();
  m.z = q.z();
  return m;
}

geometry_msgs::Pose toPoseMsg(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation) {
  geometry_msgs::Pose p;
  p.position = toPointMsg(position);
  p.orientation = toQuaternionMsg(orientation);
  return p;
}

geometry_msgs::Pose toPoseMsg(const Eigen::Isometry3d& t) {
  return toPoseMsg(t.translation(), Eigen::Quaterniond(t.linear()));
}

geometry_msgs::Transform toTransformMsg(const Eigen::Isometry3d& t) {
  geometry_msgs::Transform m;
  m.translation = toVectorMsg(t.translation());
  m.rotation = toQuaternionMsg(Eigen::Quaterniond(t.linear()));
  return m;
}

Eigen::Vector3d fromPointMsg(const geometry_msgs::Point& p) { return {p.x, p.y, p.z}; }

Eigen::Quaterniond fromQuaternionMsg(const geometry_msgs::Quaternion& q) { return {q.w, q.x, q.y, q.z}; }

bool poseFromMsg(const geometry_msgs::Pose& p, ObstaclePose* out, std::string* why) {
  const ObstaclePose pose(fromPointMsg(p.position), fromQuaternionMsg(p.orientation));
  if (validatePose(pose, why) != MapStatus::kOk) return false;
  *out = pose;
  return true;
}

}  // namespace replan
