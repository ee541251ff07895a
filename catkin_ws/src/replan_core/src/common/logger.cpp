#include "replan_core/common/logger.h"

#include <atomic>
#include <cstdarg>
#include <cstdio>
#include <mutex>
#include <vector>

namespace replan {
namespace {

std::mutex& sinkMutex() {
  static std::mutex m;
  return m;
}

LogSink& sinkRef() {
  static LogSink sink;
  return sink;
}

std::atomic<int>& minLevelRef() {
  static std::atomic<int> level{static_cast<int>(LogLevel::kInfo)};
  return level;
}

const char* levelName(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug:
      return "DEBUG";
    case LogLevel::kInfo:
      return "INFO";
    case LogLevel::kWarn:
      return "WARN";
    case LogLevel::kError:
      return "ERROR";
  }
  return "?";
}

void emit(LogLevel level, const std::string& logger, const char* fmt, va_list args) {
  if (static_cast<int>(level) < minLevelRef().load(std::memory_order_relaxed)) return;
  va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, copy);
  va_end(copy);
  std::vector<char> buffer(static_cast<size_t>(n > 0 ? n : 0) + 1);
  std::vsnprintf(buffer.data(), buffer.size(), fmt, args);
  const std::string message(buffer.data());
  std::lock_guard<std::mutex> lock(sinkMutex());
  if (sinkRef()) {
    sinkRef()(level, logger, message);
  } else {
    std::fprintf(stderr, "[%s] [%s] %s\n", levelName(level), logger.c_str(), message.c_str());
  }
}

}  // namespace

void setLogSink(LogSink sink) {
  std::lock_guard<std::mutex> lock(sinkMutex());
  sinkRef() = std::move(sink);
}

void setMinLogLevel(LogLevel level) { minLevelRef().store(static_cast<int>(level)); }
LogLevel minLogLevel() { return static_cast<LogLevel>(minLevelRef().load()); }

#define REPLAN_DEFINE_LOG_METHOD(method, level)     \
  void Logger::method(const char* fmt, ...) const { \
    va_list args;                                   \
    va_start(args, fmt);                            \
    emit(level, name_, fmt, args);                  \
    va_end(args);                                   \
  }

REPLAN_DEFINE_LOG_METHOD(debug, LogLevel::kDebug)
REPLAN_DEFINE_LOG_METHOD(info, LogLevel::kInfo)
REPLAN_DEFINE_LOG_METHOD(warn, LogLevel::kWarn)
REPLAN_DEFINE_LOG_METHOD(error, LogLevel::kError)

}  // namespace replan
