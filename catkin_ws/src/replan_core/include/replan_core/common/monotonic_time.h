/// @file
/// CLOCK_MONOTONIC in ns, and sleeping to an absolute deadline on it: the time base of the controller's loop and of
/// the simulator's pacing. Both real-time safe (no allocation, no lock).
#pragma once

#include <cstdint>

namespace replan {

/// CLOCK_MONOTONIC, ns.
int64_t monotonicNowNs();

/// Sleeps until CLOCK_MONOTONIC reaches `deadline_ns` (clock_nanosleep, TIMER_ABSTIME), resuming after signals.
void sleepUntilMonotonicNs(int64_t deadline_ns);

}  // namespace replan
