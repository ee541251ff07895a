#include "replan_ros/diagnostic_values.h"

namespace replan {

void addDiagnosticValue(diagnostic_msgs::DiagnosticStatus* status, const std::string& key, const std::string& value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  kv.value = value;
  status->values.push_back(kv);
}

}  // namespace replan
