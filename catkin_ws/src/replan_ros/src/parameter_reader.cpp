#include "replan_ros/parameter_reader.h"

#include <sstream>

namespace replan {

void ParameterReader::logValue(const std::string& name, const std::string& value, bool defaulted) {
  ROS_INFO("parameter %s = %s%s", nh_.resolveName(name).c_str(), value.c_str(), defaulted ? " (default)" : "");
}

double ParameterReader::number(const std::string& name, double fallback, double min, double max) {
  return number(name, fallback, ParameterRange::closed(min, max));
}

double ParameterReader::number(const std::string& name, double fallback, const ParameterRange& range) {
  double value = fallback;
  const bool set = nh_.hasParam(name);
  if (set && !nh_.getParam(name, value)) {
    int as_int = 0;
    if (nh_.getParam(name, as_int)) {
      value = as_int;
    } else {
      errors_ += name + ": not a number; ";
      return fallback;
    }
  }
  if (!range.contains(value)) {
    std::ostringstream os;
    os << name << " = " << value << " outside " << range.toString() << "; ";
    errors_ += os.str();
    return fallback;
  }
  std::ostringstream os;
  os << value;
  logValue(name, os.str(), !set);
  return value;
}

int ParameterReader::integer(const std::string& name, int fallback, int min, int max) {
  return integer(name, fallback, ParameterRange::closed(min, max));
}

int ParameterReader::integer(const std::string& name, int fallback, const ParameterRange& range) {
  int value = fallback;
  const bool set = nh_.hasParam(name);
  if (set && !nh_.getParam(name, value)) {
    errors_ += name + ": not an integer; ";
    return fallback;
  }
  if (!range.contains(value)) {
    errors_ += name + " = " + std::to_string(value) + " outside " + range.toString() + "; ";
    return fallback;
  }
  logValue(name, std::to_string(value), !set);
  return value;
}

bool ParameterReader::flag(const std::string& name, bool fallback) {
  bool value = fallback;
  const bool set = nh_.hasParam(name);
  if (set && !nh_.getParam(name, value)) {
    errors_ += name + ": not a boolean; ";
    return fallback;
  }
  logValue(name, value ? "true" : "false", !set);
  return value;
}

std::string ParameterReader::text(const std::string& name, const std::string& fallback) {
  std::string value = fallback;
  const bool set = nh_.hasParam(name);
  if (set && !nh_.getParam(name, value)) {
    errors_ += name + ": not a string; ";
    return fallback;
  }
  logValue(name, "'" + value + "'", !set);
  return value;
}

}  // namespace replan
