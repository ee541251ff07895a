/// @file
/// The time base of the 200 Hz loop. On the robot (and in a real-time simulation) it is CLOCK_MONOTONIC. In a
/// lockstep simulation it is the simulator's clock, so that the loop runs one cycle per 5 ms of simulated time
/// however fast or slow the simulation goes.
#pragma once

#include <cstdint>

namespace replan {
namespace control {

class CycleClock {
 public:
  virtual ~CycleClock() = default;
  /// Current time, ns.
  virtual int64_t nowNs() = 0;
  /// The first cycle's deadline for a loop of `period_ns` starting now (may block until the clock runs).
  virtual int64_t firstDeadline(int64_t period_ns) = 0;
  /// Blocks until nowNs() >= deadline_ns. May return early (then the caller sleeps again); real-time safe for
  /// MonotonicCycleClock.
  virtual void sleepUntil(int64_t deadline_ns) = 0;
  /// Short name for the logs ("CLOCK_MONOTONIC", "ROS /clock").
  virtual const char* name() const = 0;
};

/// CLOCK_MONOTONIC with clock_nanosleep at absolute deadlines. Real-time safe.
class MonotonicCycleClock : public CycleClock {
 public:
  int64_t nowNs() override;
  /// One period from now: the grid's phase is arbitrary.
  int64_t firstDeadline(int64_t period_ns) override { return nowNs() + period_ns; }
  void sleepUntil(int64_t deadline_ns) override;
  const char* name() const override { return "CLOCK_MONOTONIC"; }
};

}  // namespace control
}  // namespace replan
