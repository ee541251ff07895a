/// @file
/// The planner's diagnostic status (/diagnostics), from its status message.
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <replan_msgs/PlannerStatus.h>

#include <string>

namespace replan {

/// "replan_planner: replanning" for `robot`: WARN once a committed step was lost (the message says how many and
/// `last_lost`, why the last one was), or while the goal is failed (the status' message); OK otherwise. The values:
/// state, trajectory, replans, failures, committed steps saved and lost, escapes, the last change to an invalid step
/// and what it could not change, warning-time samples, rejected inputs.
diagnostic_msgs::DiagnosticStatus plannerDiagnostic(const replan_msgs::PlannerStatus& status, const std::string& robot,
                                                    const std::string& last_lost);

}  // namespace replan
