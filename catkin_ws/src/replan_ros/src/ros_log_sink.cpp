#include "replan_ros/ros_log_sink.h"

#include <ros/console.h>

#include <string>

#include "replan_core/common/logger.h"

namespace replan {

void installRosLogSink() {
  setLogSink([](LogLevel level, const std::string& logger, const std::string& message) {
    switch (level) {
      case LogLevel::kDebug:
        ROS_DEBUG_NAMED(logger, "%s", message.c_str());
        break;
      case LogLevel::kInfo:
        ROS_INFO_NAMED(logger, "%s", message.c_str());
        break;
      case LogLevel::kWarn:
        ROS_WARN_NAMED(logger, "%s", message.c_str());
        break;
      case LogLevel::kError:
        ROS_ERROR_NAMED(logger, "%s", message.c_str());
        break;
    }
  });
}

}  // namespace replan
