#include "replan_core/common/monotonic_time.h"

#include <time.h>

#include <cerrno>

namespace replan {

namespace {
constexpr int64_t kNsPerS = 1000000000;
}

int64_t monotonicNowNs() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<int64_t>(t.tv_sec) * kNsPerS + t.tv_nsec;
}

void sleepUntilMonotonicNs(int64_t deadline_ns) {
  timespec wake;
  wake.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
  wake.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR) {
  }
}

}  // namespace replan
