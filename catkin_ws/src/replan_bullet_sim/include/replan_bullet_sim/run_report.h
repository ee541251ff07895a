/// @file
/// The `run` result of docs/DESIGN.md ("Result files"): what the simulator knows itself (goal reached, fall, contacts,
/// zone violations, steps, final error) and what it reads from the planner, server and controller status topics.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace replan {
namespace sim {

struct LatencySummary {
  double p50 = 0.0, p95 = 0.0, max = 0.0;
};

struct ControllerSummary {
  uint64_t cycles = 0;
  uint64_t late_cycles_over_2_5ms = 0;
  double lateness_p50_us = 0.0, lateness_p99_us = 0.0, lateness_p999_us = 0.0, lateness_max_us = 0.0;
  bool received = false;  ///< false when no controller state was ever heard
};

struct RunResult {
  std::string scenario;
  bool reached_goal = false;
  bool fell = false;
  uint64_t robot_obstacle_contacts = 0;
  int floor_zone_violations = 0;
  double time_to_goal_s = -1.0;  ///< -1 when not reached (written as null)
  int steps_executed = 0;
  uint32_t replans = 0;
  /// Committed steps that became invalid: changed in time by the planner, and lost (taken as they were).
  uint32_t committed_steps_saved = 0, committed_steps_lost = 0;
  uint32_t escape_steps = 0;  ///< the planner's escape steps (no first step left a stance at rest)
  uint64_t trajectories_rejected = 0;
  /// Obstacle, point-cloud and floor-zone update received -> trajectory published: replan_latency_ms.
  std::vector<double> replan_latencies_ms;
  /// s, per reaction to a collision (a step found invalid, predicted or in the map): from the first update that found
  /// it to the collision's time (replan_core/replanner/collision_warnings.h): warning_time_s.
  std::vector<double> warning_times_s;
  ControllerSummary controller;
  double final_xy_error = 0.0, final_yaw_error = 0.0;
  // Extras (docs/DESIGN.md, "Result files", allows them).
  std::string end_reason;  ///< "goal reached", "fell: …", "time limit", "shutdown"
  std::string fall_reason;
  double sim_time_s = 0.0;
  double max_contact_depth_m = 0.0;
  double real_time_factor = 0.0;
  /// "wall": simulation and controller each on the wall clock; "lockstep": the controller follows the simulator's
  /// /clock, so controller lateness is measured in simulated time (late only when the simulator went on without it).
  std::string clock = "wall";
  uint64_t lockstep_timeouts = 0;  ///< 5 ms boundaries passed without the controller's command (lockstep only)
  double lockstep_from = -1.0;     ///< sim time from which every boundary waited for the controller (-1: never)
  std::vector<std::string> floor_zone_log;
  /// Goal, start signal or server rejection received -> trajectory published (a query for a new walk, from scratch
  /// or from the commit point): goal_latency_ms, apart from the replanning latency.
  std::vector<double> goal_latencies_ms;
  /// How far the physics steps came after their wall-clock deadlines (real time, or lockstep_speed x real time),
  /// ms, and how far the simulation stayed behind real time for good at the end (s): on the wall clock, the physics
  /// lagging the controller. 0 when unpaced.
  double sim_lag_p99_ms = 0.0, sim_lag_max_ms = 0.0;
  double sim_behind_real_time_s = 0.0;
  /// How old the controller's commands were when the physics took them (ms since the instant each is stamped for):
  /// transport and scheduling delay; the servos extrapolate over it up to ServoOptions::extrapolation_horizon.
  double command_age_p99_ms = 0.0, command_age_max_ms = 0.0;
  /// Physics steps x joints whose servo torque reached the URDF effort limit (PdMotors::saturations): a walk that
  /// tracks its plan keeps this near 0; jumps of the targets or a robot fighting an obstacle raise it.
  uint64_t servo_saturations = 0;
  bool sim_realtime_scheduling = false;  ///< the physics thread ran SCHED_FIFO (wall clock, when granted)
  /// The nodes' CPU time from the start signal to the end of the run (CpuBudget::toJson), "" when not measured.
  std::string cpu_budget_json;
};

/// Nearest-rank percentile, q in [0, 1]; 0 for an empty set.
double percentile(std::vector<double> values, double q);
LatencySummary summarize(const std::vector<double>& values);

/// warning_time_s of the run result: min, p50 and max (s); nulls without a sample.
std::string warningJson(const std::vector<double>& warnings_s);
/// The JSON document, fields named exactly as in docs/DESIGN.md.
std::string toJson(const RunResult& r);
/// Writes toJson(r) to `path`; false with the reason.
bool writeRunResult(const RunResult& r, const std::string& path, std::string* error);

}  // namespace sim
}  // namespace replan
