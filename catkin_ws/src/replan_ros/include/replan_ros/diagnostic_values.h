/// @file
/// Filling a node's diagnostic_msgs status.
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>

#include <string>

namespace replan {

/// Appends key = value to a diagnostic status.
void addDiagnosticValue(diagnostic_msgs::DiagnosticStatus* status, const std::string& key, const std::string& value);

}  // namespace replan
