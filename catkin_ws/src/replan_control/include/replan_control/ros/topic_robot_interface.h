/// @file
/// The simulator's robot interface: the loop's commands go out on a JointCommand topic, the measured state
/// comes in on a MeasuredState topic. The loop never touches ROS: it pushes into a lock-free ring and posts
/// a semaphore (sem_post never blocks); a publisher thread drains the ring and publishes. In lockstep
/// (followLockstep()), the loop's thread does that ROS work itself, and the measured states are its ticks.
#pragma once

#include <replan_msgs/MeasuredState.h>
#include <ros/ros.h>
#include <semaphore.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "replan_control/cycle_clock.h"
#include "replan_control/robot_interface.h"
#include "replan_control/ros/lockstep_cycle_clock.h"
#include "replan_control/spsc_ring.h"

namespace replan {
namespace control {

class TopicRobotInterface : public RobotInterface {
 public:
  /// Publishes on `command_topic`, subscribes to `measured_topic` (relative to `nh`); `frame_id` stamps the
  /// command header. The publisher thread starts here.
  TopicRobotInterface(ros::NodeHandle& nh, const std::string& command_topic, const std::string& measured_topic,
                      const std::vector<std::string>& joint_names, const std::string& frame_id);
  ~TopicRobotInterface() override;

  /// Real-time safe: copies into the ring and posts the semaphore. A full ring drops the command (counted).
  /// In lockstep: publishes at once, on the caller's thread (not real-time safe).
  void write(const JointCommandData& command) override;
  /// Real-time safe: the newest measured state received since the last call.
  bool readMeasured(MeasuredStateData* measured) override;

  /// Each command is stamped with its cycle's deadline (JointCommandData::deadline_ns) in ROS time, not with the
  /// instant it is sent, so that the robot side can tell how old a command is. By default the loop runs on
  /// CLOCK_MONOTONIC and the publisher thread converts the deadline.
  ///
  /// A lockstep simulation: the loop's clock is `clock`, ROS time itself (a deadline is its own stamp), and since
  /// nothing is real time there, the loop's thread does the ROS work itself: write() publishes at once, and the
  /// measured state is received on the clock's queue, which the loop serves while it waits. Each measured state's
  /// stamp advances `clock` (LockstepCycleClock::advance), a state with a bad payload too, so that the simulator is
  /// never left waiting for the command of a boundary; a state whose stamp is not a tick is rejected and counted
  /// (measuredRejected()). Call before the loop starts; `clock` must outlive the interface.
  void followLockstep(LockstepCycleClock* clock);

  /// The ROS time of a cycle's deadline on the loop's clock (JointCommandData::deadline_ns): itself in lockstep,
  /// else now less the time passed since it on CLOCK_MONOTONIC.
  ros::Time stampOf(int64_t deadline_ns);

  /// Waits (wall time, not real-time safe) until a subscriber is connected to the command topic or `timeout_s`
  /// passes, or ROS shuts down. True when connected.
  bool waitForSubscriber(double timeout_s) const;

  uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  uint64_t published() const { return published_.load(std::memory_order_relaxed); }
  uint64_t measuredRejected() const { return measured_rejected_.load(std::memory_order_relaxed); }

 private:
  void publisherMain();
  void subscribeMeasured(ros::CallbackQueueInterface* queue);
  void prepare(replan_msgs::JointCommand* msg) const;
  /// Fills `msg` from `command`, stamps it and publishes it.
  void publish(const JointCommandData& command, const ros::Time& stamp, replan_msgs::JointCommand* msg);
  void onMeasured(const replan_msgs::MeasuredState::ConstPtr& msg);

  ros::NodeHandle nh_;
  std::string measured_topic_;
  ros::Publisher publisher_;
  LockstepCycleClock* lockstep_clock_ = nullptr;  ///< followLockstep(): write() publishes, the states tick
  replan_msgs::JointCommand inline_msg_;          ///< the message write() fills, with the names allocated once
  ros::Subscriber subscriber_;
  std::vector<std::string> joint_names_;
  std::string frame_id_;
  MonotonicCycleClock monotonic_clock_;  ///< the loop's clock unless in lockstep
  SpscRing<JointCommandData, 128> commands_;
  SpscRing<MeasuredStateData, 8> measured_;
  sem_t available_;
  std::atomic<bool> quit_{false};
  std::atomic<uint64_t> dropped_{0};
  std::atomic<uint64_t> published_{0};
  std::atomic<uint64_t> measured_rejected_{0};
  std::thread thread_;
};

}  // namespace control
}  // namespace replan
