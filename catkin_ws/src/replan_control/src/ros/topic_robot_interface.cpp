#include "replan_control/ros/topic_robot_interface.h"

#include <replan_msgs/JointCommand.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>

#include "replan_control/ros/conversions.h"

namespace replan {
namespace control {

TopicRobotInterface::TopicRobotInterface(ros::NodeHandle& nh, const std::string& command_topic,
                                         const std::string& measured_topic, const std::vector<std::string>& joint_names,
                                         const std::string& frame_id)
    : nh_(nh), measured_topic_(measured_topic), joint_names_(joint_names), frame_id_(frame_id) {
  sem_init(&available_, 0, 0);
  // 1 s of commands per connection before roscpp drops for a slow subscriber.
  publisher_ = nh.advertise<replan_msgs::JointCommand>(command_topic, 200);
  subscribeMeasured(nullptr);
  thread_ = std::thread(&TopicRobotInterface::publisherMain, this);
}

void TopicRobotInterface::subscribeMeasured(ros::CallbackQueueInterface* queue) {
  ros::SubscribeOptions ops;
  ops.init<replan_msgs::MeasuredState>(measured_topic_, 10,
                                       [this](const replan_msgs::MeasuredState::ConstPtr& m) { onMeasured(m); });
  ops.callback_queue = queue;  // null: the node's global queue
  ops.transport_hints = ros::TransportHints().tcpNoDelay();
  subscriber_ = nh_.subscribe(ops);
}

void TopicRobotInterface::followLockstep(LockstepCycleClock* clock) {
  prepare(&inline_msg_);
  lockstep_clock_ = clock;
  subscriber_.shutdown();
  subscribeMeasured(clock->queue());
}

void TopicRobotInterface::prepare(replan_msgs::JointCommand* msg) const {
  msg->header.frame_id = frame_id_;
  msg->name = joint_names_;
}

TopicRobotInterface::~TopicRobotInterface() {
  quit_.store(true);
  sem_post(&available_);
  if (thread_.joinable()) thread_.join();
  sem_destroy(&available_);
}

void TopicRobotInterface::write(const JointCommandData& command) {
  if (lockstep_clock_) {
    publish(command, stampOf(command.deadline_ns), &inline_msg_);
    return;
  }
  if (!commands_.push(command)) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  sem_post(&available_);
}

bool TopicRobotInterface::readMeasured(MeasuredStateData* measured) {
  bool any = false;
  while (measured_.pop(measured)) any = true;
  return any;
}

void TopicRobotInterface::onMeasured(const replan_msgs::MeasuredState::ConstPtr& msg) {
  // In lockstep the stamp is the loop's tick: taken before the payload is checked, so that a bad state still lets
  // the loop answer its boundary (with the last good state).
  const bool tick_refused =
      lockstep_clock_ && !lockstep_clock_->advance(static_cast<int64_t>(msg->header.stamp.toNSec()));
  MeasuredStateData m;
  fromMessage(*msg, &m);
  const double qn = m.base_orientation.norm();
  if (tick_refused || !m.base_position.allFinite() || !m.zmp.allFinite() || !std::isfinite(qn) ||
      std::abs(qn - 1.0) > 1e-3 || !std::isfinite(m.left_normal_force) || !std::isfinite(m.right_normal_force)) {
    const uint64_t n = measured_rejected_.fetch_add(1, std::memory_order_relaxed) + 1;
    if (tick_refused) {
      ROS_WARN_THROTTLE(5.0,
                        "controller: rejected a measured state stamped %.3f s: not the next lockstep boundary after "
                        "%.3f s (%lu rejected so far)",
                        msg->header.stamp.toSec(), 1e-9 * static_cast<double>(lockstep_clock_->nowNs()),
                        static_cast<unsigned long>(n));
    } else {
      ROS_WARN_THROTTLE(5.0,
                        "controller: rejected a measured state (non-finite value or quaternion norm %.4f; %lu so far)",
                        qn, static_cast<unsigned long>(n));
    }
    return;
  }
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  m.stamp_ns = static_cast<int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
  measured_.push(m);  // a full ring means the loop is not reading: dropping the newest is harmless
}

bool TopicRobotInterface::waitForSubscriber(double timeout_s) const {
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && publisher_.getNumSubscribers() == 0 && ros::WallTime::now() < give_up)
    ros::WallDuration(0.01).sleep();
  return publisher_.getNumSubscribers() > 0;
}

ros::Time TopicRobotInterface::stampOf(int64_t deadline_ns) {
  if (deadline_ns <= 0) return ros::Time::now();  // no cycle has run
  if (lockstep_clock_) return ros::Time().fromNSec(static_cast<uint64_t>(deadline_ns));
  const uint64_t since_deadline = static_cast<uint64_t>(std::max<int64_t>(0, monotonic_clock_.nowNs() - deadline_ns));
  const ros::Time now = ros::Time::now();
  return since_deadline < now.toNSec() ? now - ros::Duration().fromNSec(static_cast<int64_t>(since_deadline)) : now;
}

void TopicRobotInterface::publish(const JointCommandData& command, const ros::Time& stamp,
                                  replan_msgs::JointCommand* msg) {
  toMessage(command, msg);
  msg->header.stamp = stamp;
  publisher_.publish(*msg);
  published_.fetch_add(1, std::memory_order_relaxed);
}

void TopicRobotInterface::publisherMain() {
  replan_msgs::JointCommand msg;
  prepare(&msg);
  JointCommandData command;
  while (!quit_.load()) {
    timespec deadline;
    clock_gettime(CLOCK_REALTIME, &deadline);
    deadline.tv_nsec += 100000000;
    if (deadline.tv_nsec >= 1000000000) {
      deadline.tv_nsec -= 1000000000;
      ++deadline.tv_sec;
    }
    if (sem_timedwait(&available_, &deadline) != 0) continue;
    while (commands_.pop(&command)) publish(command, stampOf(command.deadline_ns), &msg);
  }
}

}  // namespace control
}  // namespace replan
