#include "replan_control/ros/ros_cycle_clock.h"

#include <ros/ros.h>
#include <time.h>

namespace replan {
namespace control {

namespace {
void wallSleepNs(long ns) {
  timespec t{0, ns};
  nanosleep(&t, nullptr);
}
}  // namespace

int64_t RosCycleClock::nowNs() { return static_cast<int64_t>(ros::Time::now().toNSec()); }

int64_t RosCycleClock::firstDeadline(int64_t period_ns) {
  int64_t now = nowNs();
  while (now == 0 && ros::ok()) {
    wallSleepNs(1000000);
    now = nowNs();
  }
  // The next boundary at or after now, never the one before: a first deadline in the past counted the first cycle
  // late by up to a period whenever the loop started while the simulator was between two boundaries.
  return ((now + period_ns - 1) / period_ns) * period_ns;
}

void RosCycleClock::sleepUntil(int64_t deadline_ns) {
  for (int i = 0; i < 20 && nowNs() < deadline_ns; ++i) wallSleepNs(50000);
}

}  // namespace control
}  // namespace replan
