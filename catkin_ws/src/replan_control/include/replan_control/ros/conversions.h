/// @file
/// replan_msgs <-> controller data. Conversions check sizes and report why a message does not fit.
#pragma once

#include <replan_msgs/JointCommand.h>
#include <replan_msgs/LowerBodySample.h>
#include <replan_msgs/LowerBodyTrajectory.h>
#include <replan_msgs/MeasuredState.h>

#include <string>
#include <vector>

#include "replan_control/control_sample.h"

namespace replan {
namespace control {

/// False (with a reason) when the sample has not exactly kLegJoints leg positions. Values are not checked.
bool fromMessage(const replan_msgs::LowerBodySample& msg, ControlSample* sample, std::string* error);
void toMessage(const ControlSample& sample, replan_msgs::LowerBodySample* msg);
/// Every sample of a trajectory; the error names the first bad sample.
bool fromMessage(const replan_msgs::LowerBodyTrajectory& msg, std::vector<ControlSample>* samples, std::string* error);
void fromMessage(const replan_msgs::MeasuredState& msg, MeasuredStateData* measured);
/// Fills position/velocity/references; `msg->name` must already hold the joint names (set once).
void toMessage(const JointCommandData& command, replan_msgs::JointCommand* msg);

}  // namespace control
}  // namespace replan
