/// @file
/// The loop's time base in lockstep (use_sim_time): the stamps of the measured states a lockstep simulator sends at
/// each 5 ms boundary of its clock, just before it stops for the command of that boundary. The state is the tick: the
/// loop wakes once per boundary with the state of that boundary, and /clock, the same instants on another topic, is
/// not needed (each message a boundary brings costs roscpp's poll thread and the loop a wake-up). Lateness is measured
/// in simulated time (a cycle is late only when the simulator had to advance without its command).
/// Not real-time safe (the ticks' callback queue takes a mutex and may allocate): for simulation only.
#pragma once

#include <ros/callback_queue.h>

#include <atomic>
#include <cstdint>

#include "replan_control/cycle_clock.h"

namespace replan {
namespace control {

class LockstepCycleClock : public CycleClock {
 public:
  /// The largest step a boundary's stamp may make past the last one, ns: a lockstep simulator sends every boundary
  /// (5 ms apart); a stamp further ahead is not a boundary of that simulator (another publisher, a corrupt header).
  static constexpr int64_t kMaxTickStepNs = 1000000000;

  /// Takes the stamp of a boundary's measured state (ROS time, ns), from a subscription on queue(), so on the loop's
  /// thread. The last boundary again is no tick but fine (the simulator resends it while the controller starts).
  /// False (the clock unchanged) for a stamp before the last one, or more than kMaxTickStepNs past it: not a
  /// boundary of this simulator.
  bool advance(int64_t stamp_ns);
  /// The last boundary's stamp, ns; 0 before the first.
  int64_t nowNs() override;
  /// Waits for the first boundary (or ROS shutdown): the cycles are on its grid of multiples of the period (the
  /// simulator's boundaries are multiples of 5 ms of its clock).
  int64_t firstDeadline(int64_t period_ns) override;
  /// Takes the boundaries that have arrived, or waits for the next one, at most 100 ms of wall time so that the
  /// caller can quit.
  void sleepUntil(int64_t deadline_ns) override;
  /// The queue the loop's thread serves in sleepUntil(): a subscription on it is called on the loop's thread.
  ros::CallbackQueue* queue() { return &queue_; }
  const char* name() const override { return "lockstep: the measured state's boundary stamps"; }

 private:
  std::atomic<int64_t> latest_ns_{0};  ///< the last boundary; 0 before the first
  ros::CallbackQueue queue_;
};

}  // namespace control
}  // namespace replan
