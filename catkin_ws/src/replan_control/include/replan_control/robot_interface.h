/// @file
/// What the 200 Hz loop talks to: the robot, or the simulator standing in for it. The simulator's
/// implementation publishes ROS topics (ros/topic_robot_interface.h); a real robot's driver replaces it.
#pragma once

#include "replan_control/control_sample.h"

namespace replan {
namespace control {

class RobotInterface {
 public:
  virtual ~RobotInterface() = default;
  /// Sends the command of one cycle. Called from the 200 Hz loop: must be real-time safe (no allocation,
  /// no blocking lock, no logging, no blocking system call).
  virtual void write(const JointCommandData& command) = 0;
  /// The newest measured state received since the last call, if any. Real-time safe.
  virtual bool readMeasured(MeasuredStateData* measured) {
    (void)measured;
    return false;
  }
};

}  // namespace control
}  // namespace replan
