#include "replan_control/cycle_clock.h"

#include <time.h>

#include <cerrno>

namespace replan {
namespace control {

namespace {
constexpr int64_t kNsPerS = 1000000000;
}

int64_t MonotonicCycleClock::nowNs() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<int64_t>(t.tv_sec) * kNsPerS + t.tv_nsec;
}

void MonotonicCycleClock::sleepUntil(int64_t deadline_ns) {
  timespec wake;
  wake.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
  wake.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR) {
  }
}

}  // namespace control
}  // namespace replan
