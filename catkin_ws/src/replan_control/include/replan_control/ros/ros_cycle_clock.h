/// @file
/// The loop's time base under use_sim_time: the simulator's /clock. A lockstep simulator stops at every 5 ms
/// boundary until it has the command of that cycle, so the loop follows simulated time and its lateness is
/// measured in simulated time (a cycle is late only when the simulator had to advance without its command).
/// Not real-time safe (ros::Time::now() takes roscpp's clock mutex): for simulation only.
#pragma once

#include "replan_control/cycle_clock.h"

namespace replan {
namespace control {

class RosCycleClock : public CycleClock {
 public:
  int64_t nowNs() override;
  /// Waits for the first /clock message (or ROS shutdown), then the grid of multiples of the period from the next
  /// boundary at or after the first reading on (a deadline in the past would count the first cycle late): the
  /// simulator's control boundaries are multiples of 5 ms of its clock.
  int64_t firstDeadline(int64_t period_ns) override;
  /// Polls the clock every 50 us of wall time, returning after at most 1 ms so that the caller can quit.
  void sleepUntil(int64_t deadline_ns) override;
  const char* name() const override { return "ROS /clock (use_sim_time)"; }
};

}  // namespace control
}  // namespace replan
