/// @file
/// The loop's time base under use_sim_time: the simulator's /clock. A lockstep simulator stops at every 5 ms
/// boundary until it has the command of that cycle, so the loop follows simulated time and its lateness is
/// measured in simulated time (a cycle is late only when the simulator had to advance without its command).
/// Not real-time safe (the ticks' callback queue takes a mutex and may allocate): for simulation only.
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include <atomic>

#include "replan_control/cycle_clock.h"

namespace replan {
namespace control {

class RosCycleClock : public CycleClock {
 public:
  ~RosCycleClock() override;
  /// Subscribes to /clock on a queue of its own, which the loop's thread serves in sleepUntil(): a tick wakes the
  /// loop directly, with no spinner thread between them and no timeout polling (each wake-up of a thread costs
  /// tens of microseconds on a virtual machine). Call before the clock is used.
  void connect(ros::NodeHandle& nh);
  /// The last /clock received on that subscription, ns; 0 before the first (roscpp updates ros::Time::now() from a
  /// subscription of its own, on another thread, so that may still be one tick behind).
  int64_t nowNs() override;
  /// Waits for the first /clock message (or ROS shutdown), then the grid of multiples of the period from the next
  /// boundary at or after the first reading on (a deadline in the past would count the first cycle late): the
  /// simulator's control boundaries are multiples of 5 ms of its clock.
  int64_t firstDeadline(int64_t period_ns) override;
  /// Takes the ticks that have arrived, or waits for the next one, at most 100 ms of wall time so that the caller
  /// can quit.
  void sleepUntil(int64_t deadline_ns) override;
  /// The queue the loop's thread serves in sleepUntil(): a subscription on it is called on the loop's thread.
  ros::CallbackQueue* queue() { return &queue_; }
  const char* name() const override { return "ROS /clock (use_sim_time)"; }

 private:
  void onClock(const rosgraph_msgs::Clock::ConstPtr& msg);
  std::atomic<int64_t> latest_ns_{0};  ///< the last /clock received; 0 before the first
  ros::CallbackQueue queue_;
  ros::Subscriber sub_;
};

}  // namespace control
}  // namespace replan
