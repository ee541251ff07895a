/// @file
/// Reading a node's private parameters: default in the call (or the struct's, through its ParameterTable), range
/// checked, each resolved value logged once.
#pragma once

#include <ros/ros.h>

#include <string>

#include "replan_core/common/parameter_table.h"

namespace replan {

class ParameterReader {
 public:
  explicit ParameterReader(const ros::NodeHandle& private_nh) : nh_(private_nh) {}

  double number(const std::string& name, double fallback, double min, double max);
  double number(const std::string& name, double fallback, const ParameterRange& range);
  int integer(const std::string& name, int fallback, int min, int max);
  int integer(const std::string& name, int fallback, const ParameterRange& range);
  bool flag(const std::string& name, bool fallback);
  std::string text(const std::string& name, const std::string& fallback);

  /// Every entry of `table` as ~<prefix><name>, the value in `*s` as default, the entry's range checked; a value out
  /// of range leaves the default and is reported by errors().
  template <typename S>
  void read(const ParameterTable<S>& table, S* s, const std::string& prefix = "") {
    for (const ParameterEntry<S>& e : table) {
      const std::string name = prefix + e.name;
      const double fallback = e.value(*s);
      if (e.isFlag()) {
        e.set(s, flag(name, fallback != 0.0) ? 1.0 : 0.0);
      } else if (e.isInteger()) {
        e.set(s, integer(name, static_cast<int>(fallback), e.range));
      } else {
        e.set(s, number(name, fallback, e.range));
      }
    }
  }

  /// False when a value was out of range or of the wrong type; errors() says which.
  bool ok() const { return errors_.empty(); }
  const std::string& errors() const { return errors_; }

 private:
  void logValue(const std::string& name, const std::string& value, bool defaulted);
  ros::NodeHandle nh_;
  std::string errors_;
};

}  // namespace replan
