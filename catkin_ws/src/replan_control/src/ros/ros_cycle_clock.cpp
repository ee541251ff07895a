#include "replan_control/ros/ros_cycle_clock.h"

namespace replan {
namespace control {

namespace {
constexpr double kTickWaitS = 0.1;  // the longest a wait for a tick blocks before the caller may check for quit
}  // namespace

RosCycleClock::~RosCycleClock() { sub_.shutdown(); }

void RosCycleClock::connect(ros::NodeHandle& nh) {
  ros::SubscribeOptions ops;
  ops.init<rosgraph_msgs::Clock>("/clock", 1, [this](const rosgraph_msgs::Clock::ConstPtr& m) { onClock(m); });
  ops.callback_queue = &queue_;
  ops.transport_hints = ros::TransportHints().tcpNoDelay();
  sub_ = nh.subscribe(ops);
}

void RosCycleClock::onClock(const rosgraph_msgs::Clock::ConstPtr& msg) {
  latest_ns_.store(static_cast<int64_t>(msg->clock.toNSec()));
}

int64_t RosCycleClock::nowNs() { return latest_ns_.load(); }

int64_t RosCycleClock::firstDeadline(int64_t period_ns) {
  while (latest_ns_.load() == 0 && ros::ok()) queue_.callAvailable(ros::WallDuration(kTickWaitS));
  // The next boundary at or after now, never the one before: a first deadline in the past counted the first cycle
  // late by up to a period whenever the loop started while the simulator was between two boundaries.
  const int64_t now = nowNs();
  return ((now + period_ns - 1) / period_ns) * period_ns;
}

void RosCycleClock::sleepUntil(int64_t deadline_ns) {
  if (latest_ns_.load() >= deadline_ns) return;
  queue_.callAvailable(ros::WallDuration(kTickWaitS));
}

}  // namespace control
}  // namespace replan
