/// @file
/// The wall-time base that paces the simulation (replan_control's CycleClock is the controller's counterpart). The
/// node uses CLOCK_MONOTONIC; the tests inject a clock that only they advance.
#pragma once

#include <cstdint>

#include "replan_core/common/monotonic_time.h"

namespace replan {
namespace sim {

class PacingClock {
 public:
  virtual ~PacingClock() = default;
  /// Current wall time, ns (monotonic).
  virtual int64_t nowNs() = 0;
  /// Blocks until nowNs() >= deadline_ns.
  virtual void sleepUntil(int64_t deadline_ns) = 0;
};

/// CLOCK_MONOTONIC with clock_nanosleep at absolute deadlines. Real-time safe.
class MonotonicPacingClock : public PacingClock {
 public:
  int64_t nowNs() override { return monotonicNowNs(); }
  void sleepUntil(int64_t deadline_ns) override { sleepUntilMonotonicNs(deadline_ns); }
};

}  // namespace sim
}  // namespace replan
