#include "replan_bullet_sim/run_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "replan_core/common/json.h"

namespace replan {
namespace sim {
namespace {

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

}  // namespace

std::string warningJson(const std::vector<double>& warnings_s) {
  if (warnings_s.empty()) return "{\"min\": null, \"p50\": null, \"max\": null}";
  return "{\"min\": " + number(*std::min_element(warnings_s.begin(), warnings_s.end())) +
         ", \"p50\": " + number(percentile(warnings_s, 0.5)) +
         ", \"max\": " + number(*std::max_element(warnings_s.begin(), warnings_s.end())) + "}";
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(q * values.size());
  const size_t i = static_cast<size_t>(std::max(1.0, rank)) - 1;
  return values[std::min(i, values.size() - 1)];
}

LatencySummary summarize(const std::vector<double>& values) {
  LatencySummary s;
  s.p50 = percentile(values, 0.50);
  s.p95 = percentile(values, 0.95);
  s.max = values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
  return s;
}

std::string toJson(const RunResult& r) {
  const LatencySummary lat = summarize(r.replan_latencies_ms), goal = summarize(r.goal_latencies_ms);
  std::ostringstream j;
  j << "{\"scenario\": " << jsonString(r.scenario) << ", \"reached_goal\": " << (r.reached_goal ? "true" : "false")
    << ", \"fell\": " << (r.fell ? "true" : "false") << ", \"robot_obstacle_contacts\": " << r.robot_obstacle_contacts
    << ", \"floor_zone_violations\": " << r.floor_zone_violations
    << ", \"time_to_goal_s\": " << (r.time_to_goal_s >= 0.0 ? number(r.time_to_goal_s) : "null")
    << ", \"steps_executed\": " << r.steps_executed << ", \"replans\": " << r.replans
    << ", \"trajectories_rejected\": " << r.trajectories_rejected
    << ", \"replan_latency_ms\": {\"p50\": " << number(lat.p50) << ", \"p95\": " << number(lat.p95)
    << ", \"max\": " << number(lat.max) << "}"
    << ", \"controller\": {\"cycles\": " << r.controller.cycles
    << ", \"late_cycles_over_2_5ms\": " << r.controller.late_cycles_over_2_5ms
    << ", \"lateness_us\": {\"p50\": " << number(r.controller.lateness_p50_us)
    << ", \"p99\": " << number(r.controller.lateness_p99_us) << ", \"p999\": " << number(r.controller.lateness_p999_us)
    << ", \"max\": " << number(r.controller.lateness_max_us)
    << "}, \"received\": " << (r.controller.received ? "true" : "false") << "}"
    << ", \"final_pose_error\": {\"xy\": " << number(r.final_xy_error) << ", \"yaw\": " << number(r.final_yaw_error)
    << "}";
  j << ", \"end_reason\": " << jsonString(r.end_reason) << ", \"fall_reason\": " << jsonString(r.fall_reason)
    << ", \"sim_time_s\": " << number(r.sim_time_s) << ", \"max_contact_depth_m\": " << number(r.max_contact_depth_m)
    << ", \"real_time_factor\": " << number(r.real_time_factor) << ", \"clock\": " << jsonString(r.clock)
    << ", \"sim_realtime_scheduling\": " << (r.sim_realtime_scheduling ? "true" : "false")
    << ", \"lockstep_timeouts\": " << r.lockstep_timeouts << ", \"lockstep_from_s\": " << number(r.lockstep_from)
    << ", \"replan_latency_samples\": " << r.replan_latencies_ms.size()
    << ", \"goal_latency_ms\": {\"p50\": " << number(goal.p50) << ", \"p95\": " << number(goal.p95)
    << ", \"max\": " << number(goal.max) << "}"
    << ", \"goal_latency_samples\": " << r.goal_latencies_ms.size()
    << ", \"committed_steps_saved\": " << r.committed_steps_saved
    << ", \"committed_steps_lost\": " << r.committed_steps_lost << ", \"escape_steps\": " << r.escape_steps
    << ", \"warning_time_s\": " << warningJson(r.warning_times_s)
    << ", \"warning_time_samples\": " << r.warning_times_s.size() << ", \"floor_zone_log\": [";
  for (size_t i = 0; i < r.floor_zone_log.size(); ++i) j << (i ? ", " : "") << jsonString(r.floor_zone_log[i]);
  j << "], \"sim_lag_ms\": {\"p99\": " << number(r.sim_lag_p99_ms) << ", \"max\": " << number(r.sim_lag_max_ms)
    << "}, \"sim_behind_real_time_s\": " << number(r.sim_behind_real_time_s)
    << ", \"command_age_ms\": {\"p99\": " << number(r.command_age_p99_ms)
    << ", \"max\": " << number(r.command_age_max_ms) << "}, \"servo_saturations\": " << r.servo_saturations
    << ", \"cpu\": " << (r.cpu_budget_json.empty() ? "null" : r.cpu_budget_json) << "}\n";
  return j.str();
}

bool writeRunResult(const RunResult& r, const std::string& path, std::string* error) {
  std::ofstream out(path);
  if (!out) {
    if (error) *error = "cannot write '" + path + "'";
    return false;
  }
  out << toJson(r);
  if (!out.good()) {
    if (error) *error = "write to '" + path + "' failed";
    return false;
  }
  return true;
}

}  // namespace sim
}  // namespace replan
