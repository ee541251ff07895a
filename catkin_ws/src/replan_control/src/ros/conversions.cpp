#include "replan_control/ros/conversions.h"

namespace replan {
namespace control {
namespace {

void toPoint(const Eigen::Vector3d& v, geometry_msgs::Point* p) {
  p->x = v.x();
  p->y = v.y();
  p->z = v.z();
}
Eigen::Vector3d fromPoint(const geometry_msgs::Point& p) { return {p.x, p.y, p.z}; }
void toPose(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation, geometry_msgs::Pose* pose) {
  toPoint(position, &pose->position);
  pose->orientation.w = orientation.w();
  pose->orientation.x = orientation.x();
  pose->orientation.y = orientation.y();
  pose->orientation.z = orientation.z();
}
Eigen::Quaterniond fromQuaternion(const geometry_msgs::Quaternion& q) { return {q.w, q.x, q.y, q.z}; }

}  // namespace

bool fromMessage(const replan_msgs::LowerBodySample& msg, ControlSample* sample, std::string* error) {
  if (msg.leg_positions.size() != static_cast<size_t>(kLegJoints)) {
    *error =
        "has " + std::to_string(msg.leg_positions.size()) + " leg positions, expected " + std::to_string(kLegJoints);
    return false;
  }
  for (int j = 0; j < kLegJoints; ++j) sample->q[j] = msg.leg_positions[static_cast<size_t>(j)];
  sample->v.fill(0.0);
  sample->base_position = fromPoint(msg.base_pose.position);
  sample->base_orientation = fromQuaternion(msg.base_pose.orientation);
  sample->com = fromPoint(msg.com);
  sample->zmp = fromPoint(msg.zmp);
  sample->support = msg.support;
  sample->step_index = msg.step_index;
  return true;
}

void toMessage(const ControlSample& sample, replan_msgs::LowerBodySample* msg) {
  msg->leg_positions.assign(sample.q.begin(), sample.q.end());
  toPose(sample.base_position, sample.base_orientation, &msg->base_pose);
  toPoint(sample.com, &msg->com);
  toPoint(sample.zmp, &msg->zmp);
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
  m->base_position = fromPoint(msg.base_pose.position);
  m->base_orientation = fromQuaternion(msg.base_pose.orientation);
  m->base_linear_velocity = Eigen::Vector3d(msg.base_twist.linear.x, msg.base_twist.linear.y, msg.base_twist.linear.z);
  m->base_angular_velocity =
      Eigen::Vector3d(msg.base_twist.angular.x, msg.base_twist.angular.y, msg.base_twist.angular.z);
  m->zmp = fromPoint(msg.zmp);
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
  toPose(c.base_position, c.base_orientation, &msg->base_reference);
  toPoint(c.com, &msg->com_reference);
  toPoint(c.zmp, &msg->zmp_reference);
  msg->support = c.support;
  msg->step_index = c.step_index;
}

}  // namespace control
}  // namespace replan
