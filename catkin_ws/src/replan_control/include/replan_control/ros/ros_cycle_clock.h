/// @file
/// The loop's time base under use_sim_time: the simulator's /clock. A lockstep simulator stops at every 5 ms
/// boundary until it has the command of that cycle, so the loop follows simulated time and its lateness is
/// measured in simulated time (a cycle is late only when the simulator had to advance without its command).
/// Not real-time safe (ros::Time::now() takes roscpp's clock mutex): for simulation only.
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <semaphore.h>

#include <atomic>
#include <memory>

#include "replan_control/cycle_clock.h"

namespace replan {
namespace control {

class RosCycleClock : public CycleClock {
 public:
  RosCycleClock();
  ~RosCycleClock() override;
  /// Subscribes to /clock (a queue and a thread of its own): each tick then wakes sleepUntil() at once instead of
  /// the loop polling the clock every 50 us (which cost about a third of a core at 200 Hz).
  void connect(ros::NodeHandle& nh);
  int64_t nowNs() override;
  /// Waits for the first /clock message (or ROS shutdown), then the grid of multiples of the period from the next
  /// boundary at or after the first reading on (a deadline in the past would count the first cycle late): the
  /// simulator's control boundaries are multiples of 5 ms of its clock.
  int64_t firstDeadline(int64_t period_ns) override;
  /// Connected: sleeps until the next /clock tick, at most 1 ms of wall time, so that the caller can quit. Not
  /// connected: polls the clock every 50 us, for at most 1 ms.
  void sleepUntil(int64_t deadline_ns) override;
  const char* name() const override { return "ROS /clock (use_sim_time)"; }

 private:
  void onClock(const rosgraph_msgs::Clock::ConstPtr& msg);
  void poll(int64_t deadline_ns);
  sem_t tick_;
  std::atomic<int64_t> latest_ns_{0};  ///< the last /clock received
  ros::CallbackQueue queue_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
  ros::Subscriber sub_;
};

}  // namespace control
}  // namespace replan
