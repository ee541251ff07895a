#include "replan_control/ros/lockstep_cycle_clock.h"

#include <ros/ros.h>

namespace replan {
namespace control {

namespace {
constexpr double kTickWaitS = 0.1;  // the longest a wait for a tick blocks before the caller may check for quit
}  // namespace

bool LockstepCycleClock::advance(int64_t stamp_ns) {
  const int64_t last = latest_ns_.load();
  if (stamp_ns <= 0 || stamp_ns < last || (last > 0 && stamp_ns - last > kMaxTickStepNs)) return false;
  latest_ns_.store(stamp_ns);
  return true;
}

int64_t LockstepCycleClock::nowNs() { return latest_ns_.load(); }

int64_t LockstepCycleClock::firstDeadline(int64_t period_ns) {
  while (latest_ns_.load() == 0 && ros::ok()) queue_.callAvailable(ros::WallDuration(kTickWaitS));
  // The next boundary at or after now, never the one before: a first deadline in the past would count the first
  // cycle late.
  const int64_t now = nowNs();
  return ((now + period_ns - 1) / period_ns) * period_ns;
}

void LockstepCycleClock::sleepUntil(int64_t deadline_ns) {
  if (latest_ns_.load() >= deadline_ns) return;
  queue_.callAvailable(ros::WallDuration(kTickWaitS));
}

}  // namespace control
}  // namespace replan
