#include "replan_planner/planner_diagnostics.h"

#include "replan_core/replanner/replanner.h"
#include "replan_ros/diagnostic_values.h"

namespace replan {

diagnostic_msgs::DiagnosticStatus plannerDiagnostic(const replan_msgs::PlannerStatus& s, const std::string& robot,
                                                    const std::string& last_lost) {
  using diagnostic_msgs::DiagnosticStatus;
  DiagnosticStatus d;
  d.name = "replan_planner: replanning";
  d.hardware_id = robot;
  const auto state = static_cast<ReplannerState>(s.state);
  if (s.committed_lost > 0) {
    d.level = DiagnosticStatus::WARN;
    d.message = std::to_string(s.committed_lost) + " committed step" + (s.committed_lost == 1 ? "" : "s") + " lost" +
                (last_lost.empty() ? "" : "; last: " + last_lost);
  } else if (state == ReplannerState::kFailed) {
    d.level = DiagnosticStatus::WARN;
    d.message = "failed: " + s.message;
  } else {
    d.level = DiagnosticStatus::OK;
    d.message = toString(state);
  }
  auto add = [&d](const std::string& key, const std::string& value) { addDiagnosticValue(&d, key, value); };
  add("state", toString(state));
  add("trajectory", std::to_string(s.plan_id));
  add("replans", std::to_string(s.replans));
  add("failures", std::to_string(s.failures));
  add("committed steps saved", std::to_string(s.committed_saved));
  add("committed steps lost", std::to_string(s.committed_lost));
  add("escape steps", std::to_string(s.escapes));
  add("last change: step", std::to_string(s.change_step));
  add("last change", s.change_step < 0 ? "none yet" : toString(static_cast<StepChange>(s.change)));
  add("last change: refused", s.change_refused);
  add("warning-time samples", std::to_string(s.warning_time_samples));
  add("rejected inputs", std::to_string(s.rejected_inputs));
  return d;
}

}  // namespace replan
