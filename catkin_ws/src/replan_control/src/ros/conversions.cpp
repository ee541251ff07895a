#include "replan_control/ros/conversions.h"

#include "replan_ros/geometry_conversions.h"

namespace replan {
namespace control {

bool fromMessage(const replan_msgs::LowerBodySample& msg, ControlSample* sample, std::string* error) {
  if (msg.leg_positions.size() != static_cast<size_t>(kLegJoints)) {
    *error =
        "has " + std::to_string(msg.leg_positions.size()) + " leg positions, expected " + std::to_string(kLegJoints);
    return false;
  }
  for (int j = 0; j < kLegJoints; ++j) sample->q[j] = msg.leg_positions[static_cast<size_t>(j)];
  sample->v.fill(0.0);
  sample->base_position = fromPointMsg(msg.base_pose.position);
  sample->base_orientation = fromQuaternionMsg(msg.base_pose.orientation);
  sample->com = fromPointMsg(msg.com);
  sample->zmp = fromPointMsg(msg.zmp);
  sample->support = msg.support;
  sample->step_index = msg.step_index;
  return true;
}

void toMessage(const ControlSample& sample, replan_msgs::LowerBodySample* msg) {
  msg->leg_positions.assign(sample.q.begin(), sample.q.end());
  msg->base_pose = toPoseMsg(sample.base_position, sample.base_orientation);
  msg->com = toPointMsg(sample.com);
  msg->zmp = toPointMsg(sample.zmp);
  msg->support = sample.support;
  msg->step_index = sample.step_index;
}

bool fromMessage(const replan_msgs::LowerBodyTrajectory& msg, std::vector<ControlSample>* samples, std::string* error) {
  samples->resize(msg.samples.size());
  for (size_t i = 0; i < msg.samples.size(); ++i) {
    std::string why;
    if (!fromMessage(msg.samples[i], &(*samples)[i], &why)) {
      *error = "sample " + std::to_string(i) + " " + why;
      return false;
    }
    (*samples)[i].trajectory_id = msg.id;
  }
  return true;
}

void fromMessage(const replan_msgs::MeasuredState& msg, MeasuredStateData* m) {
  m->base_position = fromPointMsg(msg.base_pose.position);
  m->base_orientation = fromQuaternionMsg(msg.base_pose.orientation);
  m->base_linear_velocity = Eigen::Vector3d(msg.base_twist.linear.x, msg.base_twist.linear.y, msg.base_twist.linear.z);
  m->base_angular_velocity =
      Eigen::Vector3d(msg.base_twist.angular.x, msg.base_twist.angular.y, msg.base_twist.angular.z);
  m->zmp = fromPointMsg(msg.zmp);
  m->left_normal_force = msg.left_normal_force;
  m->right_normal_force = msg.right_normal_force;
}

void toMessage(const JointCommandData& c, replan_msgs::JointCommand* msg) {
  const size_t n = static_cast<size_t>(c.num_joints);
  msg->cycle = c.cycle;
  msg->position.resize(n);
  msg->velocity.resize(n);
  for (size_t i = 0; i < n; ++i) {
    msg->position[i] = c.position[i];
    msg->velocity[i] = c.velocity[i];
  }
  msg->base_reference = toPoseMsg(c.base_position, c.base_orientation);
  msg->com_reference = toPointMsg(c.com);
  msg->zmp_reference = toPointMsg(c.zmp);
  msg->support = c.support;
  msg->step_index = c.step_index;
}

}  // namespace control
}  // namespace replan
