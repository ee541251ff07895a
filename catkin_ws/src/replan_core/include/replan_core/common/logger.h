/// @file
/// Named loggers for the ROS-free core (after MoveIt core's named loggers).
///
/// The core never prints on its own: messages go to a process-wide sink. The default sink writes to
/// stderr; ROS nodes install a sink that forwards to rosconsole so that `rosconsole` levels apply.
/// Not real-time safe: formatting allocates. Never log from the 200 Hz loop.
#pragma once

#include <functional>
#include <string>

namespace replan {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3 };

/// Receives every message at or above the minimum level. Must be thread-safe.
using LogSink = std::function<void(LogLevel level, const std::string& logger, const std::string& message)>;

/// Replaces the process-wide sink; an empty function restores the stderr sink.
void setLogSink(LogSink sink);
/// Messages below this level are dropped before formatting. Default: kInfo.
void setMinLogLevel(LogLevel level);
LogLevel minLogLevel();

/// A named logger, cheap to copy; names are dotted ("replan.gait.preview").
class Logger {
 public:
  explicit Logger(std::string name) : name_(std::move(name)) {}
  const std::string& name() const { return name_; }

  void debug(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));
  void info(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));
  void warn(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));
  void error(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));

 private:
  std::string name_;
};

}  // namespace replan
