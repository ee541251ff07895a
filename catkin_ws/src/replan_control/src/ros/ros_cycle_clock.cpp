#include "replan_control/ros/ros_cycle_clock.h"

#include <ros/callback_queue.h>
#include <time.h>

namespace replan {
namespace control {

namespace {
void wallSleepNs(long ns) {
  timespec t{0, ns};
  nanosleep(&t, nullptr);
}
}  // namespace

RosCycleClock::RosCycleClock() { sem_init(&tick_, 0, 0); }

RosCycleClock::~RosCycleClock() {
  if (spinner_) spinner_->stop();
  sub_.shutdown();
  sem_destroy(&tick_);
}

void RosCycleClock::connect(ros::NodeHandle& nh) {
  ros::SubscribeOptions ops;
  ops.init<rosgraph_msgs::Clock>("/clock", 1, [this](const rosgraph_msgs::Clock::ConstPtr& m) { onClock(m); });
  // A queue and a thread of its own: the ticks are not held up by the node's other callbacks.
  ops.callback_queue = &queue_;
  ops.transport_hints = ros::TransportHints().tcpNoDelay();
  sub_ = nh.subscribe(ops);
  spinner_ = std::make_unique<ros::AsyncSpinner>(1, &queue_);
  spinner_->start();
}

void RosCycleClock::onClock(const rosgraph_msgs::Clock::ConstPtr& msg) {
  latest_ns_.store(static_cast<int64_t>(msg->clock.toNSec()));
  sem_post(&tick_);
}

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

void RosCycleClock::poll(int64_t deadline_ns) {
  for (int i = 0; i < 20 && nowNs() < deadline_ns; ++i) wallSleepNs(50000);
}

void RosCycleClock::sleepUntil(int64_t deadline_ns) {
  if (!sub_) return poll(deadline_ns);
  while (sem_trywait(&tick_) == 0) {
  }  // ticks already seen: the clock below is at least as new
  if (nowNs() >= deadline_ns) return;
  // A tick received but not yet in ros::Time (roscpp updates it from its own /clock subscription, on another
  // thread, at about the same moment): poll for that short while.
  if (latest_ns_.load() >= deadline_ns) return poll(deadline_ns);
  timespec until;
  clock_gettime(CLOCK_REALTIME, &until);
  until.tv_nsec += 1000000;
  if (until.tv_nsec >= 1000000000) {
    until.tv_nsec -= 1000000000;
    ++until.tv_sec;
  }
  sem_timedwait(&tick_, &until);
}

}  // namespace control
}  // namespace replan
