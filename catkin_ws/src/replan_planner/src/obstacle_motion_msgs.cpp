#include "replan_planner/obstacle_motion_msgs.h"

#include <algorithm>

#include "replan_ros/geometry_conversions.h"

namespace replan {

void obstacleMotionsToMsg(const ObstacleMotionEstimator& estimator, double now, const std::string& frame_id,
                          const ros::Time& stamp, replan_msgs::ObstacleMotions* msg) {
  msg->header.frame_id = frame_id;
  msg->header.stamp = stamp;
  msg->obstacles.clear();
  for (const std::string& id : estimator.ids()) {
    ObstacleMotion m;
    if (!estimator.at(id, now, &m)) continue;
    replan_msgs::ObstacleMotion o;
    o.id = id;
    o.pose = toPoseMsg(m.position, m.orientation);
    o.twist.linear = toVectorMsg(m.velocity);
    o.twist.angular = toVectorMsg(m.angular_velocity);
    o.position_sigma = m.position_sigma;
    o.velocity_sigma = m.velocity_sigma;
    o.position_sigma_1s = m.positionSigma(1.0) + m.positionAllowance(1.0);
    o.still = m.still;
    o.stale = m.stale;
    o.oscillating = m.oscillating;
    o.envelope_center = toPointMsg(m.envelope_center);
    o.envelope_half = toVectorMsg(m.envelope_half);
    o.envelope_rotation = m.envelope_rotation;
    msg->obstacles.push_back(o);
  }
}

namespace {

// The range of an oscillating obstacle's centre, in translucent orange (the arrows' colour), at least 2 cm thick.
visualization_msgs::Marker envelopeMarker(const std_msgs::Header& header, const replan_msgs::ObstacleMotion& o,
                                          int id) {
  visualization_msgs::Marker b;
  b.header = header;
  b.ns = "obstacle_envelope";
  b.id = id;
  b.type = visualization_msgs::Marker::CUBE;
  b.action = visualization_msgs::Marker::ADD;
  b.pose.position = o.envelope_center;
  b.pose.orientation.w = 1.0;
  b.scale.x = std::max(0.02, 2.0 * o.envelope_half.x);
  b.scale.y = std::max(0.02, 2.0 * o.envelope_half.y);
  b.scale.z = std::max(0.02, 2.0 * o.envelope_half.z);
  b.color.r = 1.0;
  b.color.g = 0.45;
  b.color.a = 0.25;
  return b;
}

}  // namespace

void obstacleMotionMarkers(const replan_msgs::ObstacleMotions& motions, visualization_msgs::MarkerArray* markers) {
  markers->markers.clear();
  visualization_msgs::Marker clear;
  clear.header = motions.header;
  clear.ns = "obstacle_motion";
  clear.action = visualization_msgs::Marker::DELETEALL;
  markers->markers.push_back(clear);
  int id = 0;
  for (const replan_msgs::ObstacleMotion& o : motions.obstacles) {
    if (o.oscillating) {
      markers->markers.push_back(envelopeMarker(motions.header, o, id++));
      continue;
    }
    if (o.still) continue;
    visualization_msgs::Marker a;
    a.header = motions.header;
    a.ns = "obstacle_motion";
    a.id = id++;
    a.type = visualization_msgs::Marker::ARROW;
    a.action = visualization_msgs::Marker::ADD;
    a.pose.orientation.w = 1.0;
    geometry_msgs::Point from = o.pose.position, to = from;
    to.x += o.twist.linear.x;
    to.y += o.twist.linear.y;
    to.z += o.twist.linear.z;
    a.points = {from, to};
    a.scale.x = 0.04;  // shaft diameter
    a.scale.y = 0.09;  // head diameter
    a.scale.z = 0.12;  // head length
    a.color.r = 1.0;
    a.color.g = 0.45;
    a.color.a = 0.9;
    markers->markers.push_back(a);
  }
}

}  // namespace replan
