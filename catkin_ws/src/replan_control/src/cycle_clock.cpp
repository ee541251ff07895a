#include "replan_control/cycle_clock.h"

#include "replan_core/common/monotonic_time.h"

namespace replan {
namespace control {

int64_t MonotonicCycleClock::nowNs() { return monotonicNowNs(); }

void MonotonicCycleClock::sleepUntil(int64_t deadline_ns) { sleepUntilMonotonicNs(deadline_ns); }

}  // namespace control
}  // namespace replan
