/// @file
/// Routes replan_core's named loggers (replan::Logger, "replan.<module>") to rosconsole, one named rosconsole
/// logger per core logger, so that `rosconsole set` and the launch's log levels act per module.
#pragma once

namespace replan {

/// Installs the sink for the whole process; call once at node start-up, before anything logs.
void installRosLogSink();

}  // namespace replan
