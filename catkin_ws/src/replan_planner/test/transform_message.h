// A tf message for hand-filled tf2 buffers in the node tests.
#pragma once

#include <geometry_msgs/TransformStamped.h>

#include <Eigen/Geometry>
#include <string>

namespace replan {
namespace testing {

/// `child` in `parent` at time `t`: translation (x, y, z), then yaw about z and pitch about the new y.
inline geometry_msgs::TransformStamped transform(const std::string& parent, const std::string& child, double t,
                                                 double x, double y, double z, double yaw, double pitch = 0.0) {
  geometry_msgs::TransformStamped m;
  m.header.frame_id = parent;
  m.header.stamp = ros::Time(t);
  m.child_frame_id = child;
  m.transform.translation.x = x;
  m.transform.translation.y = y;
  m.transform.translation.z = z;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()));
  m.transform.rotation.w = q.w();
  m.transform.rotation.x = q.x();
  m.transform.rotation.y = q.y();
  m.transform.rotation.z = q.z();
  return m;
}

}  // namespace testing
}  // namespace replan
