#include "replan_ros/steady_timer.h"

namespace replan {

ros::SteadyTimer createSteadyTimer(ros::NodeHandle& nh, double period_s, const std::function<void()>& callback,
                                   bool oneshot, bool autostart) {
  return nh.createSteadyTimer(
      ros::WallDuration(period_s), [callback](const ros::SteadyTimerEvent&) { callback(); }, oneshot, autostart);
}

}  // namespace replan
