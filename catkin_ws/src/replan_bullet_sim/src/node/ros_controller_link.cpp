#include "ros_controller_link.h"

#include <ros/callback_queue.h>

namespace replan {
namespace sim {

bool RosControllerLink::connected() { return commands_ > 0 || command_sub_->getNumPublishers() > 0; }

bool RosControllerLink::hasCommandFor(double t) {
  // Stamped with its boundary by a lockstep controller.
  return !(last_command_stamp_ < ros::Time(clock_offset_ + t));
}

void RosControllerLink::serve(int64_t max_wait_ns) {
  ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(1e-9 * static_cast<double>(max_wait_ns)));
}

}  // namespace sim
}  // namespace replan
