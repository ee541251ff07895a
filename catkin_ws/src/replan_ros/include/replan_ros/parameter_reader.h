/// @file
/// Reading a node's private parameters: default in the call, range checked, each resolved value logged once.
#pragma once

#include <ros/ros.h>

#include <string>

namespace replan {

class ParameterReader {
 public:
  explicit ParameterReader(const ros::NodeHandle& private_nh) : nh_(private_nh) {}

  double number(const std::string& name, double fallback, double min, double max);
  int integer(const std::string& name, int fallback, int min, int max);
  bool flag(const std::string& name, bool fallback);
  std::string text(const std::string& name, const std::string& fallback);

  /// False when a value was out of range or of the wrong type; errors() says which.
  bool ok() const { return errors_.empty(); }
  const std::string& errors() const { return errors_; }

 private:
  void logValue(const std::string& name, const std::string& value, bool defaulted);
  ros::NodeHandle nh_;
  std::string errors_;
};

}  // namespace replan
