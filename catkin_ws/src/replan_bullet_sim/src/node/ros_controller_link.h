// The controller over ROS, as the simulator's StepPacer waits on it: the joint_command subscription, the stamps of
// the commands the node accepted, the global callback queue and the boundary it resends (the measured state and
// /clock). Not real-time safe (roscpp): simulation only.
#pragma once

#include <ros/ros.h>

#include <functional>

#include "replan_bullet_sim/step_pacer.h"

namespace replan {
namespace sim {

class RosControllerLink : public ControllerLink {
 public:
  /// `command_sub` outlives the link; `publish_boundary` sends the current boundary (its measured state, /clock); a
  /// command for simulated time t is stamped `clock_offset` + t.
  RosControllerLink(const ros::Subscriber* command_sub, std::function<void()> publish_boundary, double clock_offset)
      : command_sub_(command_sub), publish_boundary_(std::move(publish_boundary)), clock_offset_(clock_offset) {}

  /// The node accepted a command stamped `stamp`.
  void accepted(const ros::Time& stamp) {
    last_command_stamp_ = std::max(last_command_stamp_, stamp);
    ++commands_;
  }

  bool connected() override;
  uint64_t commands() override { return commands_; }
  bool hasCommandFor(double t) override;
  void serve(int64_t max_wait_ns) override;
  void resendBoundary() override { publish_boundary_(); }
  bool ok() override { return ros::ok(); }

 private:
  const ros::Subscriber* command_sub_;
  std::function<void()> publish_boundary_;
  double clock_offset_;
  ros::Time last_command_stamp_;
  uint64_t commands_ = 0;
};

}  // namespace sim
}  // namespace replan
