/// @file
/// Watches one closed-loop run in the simulated world: contacts with obstacles, falls, floor-zone violations, steps
/// taken (touchdowns measured at the feet), and whether the goal is reached at rest. Fills the `run` result.
#pragma once

#include <memory>
#include <string>

#include "replan_bullet_sim/contact_monitor.h"
#include "replan_bullet_sim/fall_detector.h"
#include "replan_bullet_sim/floor_zone_monitor.h"
#include "replan_bullet_sim/run_report.h"
#include "replan_bullet_sim/simulated_world.h"
#include "replan_core/scenario/scenario.h"

namespace replan {
namespace sim {

struct RunMonitorOptions {
  FallOptions fall;
  double touchdown_force = 50.0;  ///< N: a foot above this bears weight
  double liftoff_force = 10.0;    ///< N: a foot below this is in the air
  double min_swing_time = 0.15;   ///< s in the air before a touchdown counts as a step
  double rest_speed = 0.02;       ///< m/s of the base below which the robot is at rest
  double rest_time = 1.0;         ///< s at rest within tolerance before the goal counts as reached
  bool validate(std::string* error) const;
};

enum class RunState { kRunning, kGoalReached, kFell, kTimeLimit };

class RunMonitor {
 public:
  RunMonitor(const Scenario& scenario, const SimulatedWorld& world, const RunMonitorOptions& options);
  /// After every physics step. `run_time` is the scenario time (since the start signal), < 0 before the start.
  /// Real-time safe except on the step where a fall or a violation is first recorded (formats a message).
  RunState update(const SimulatedWorld& world, double run_time);
  void setGoal(const Pose2D& goal) { goal_ = goal; }
  const Pose2D& goal() const { return goal_; }
  /// Feet centre on the floor: mean of the sole positions, mean heading.
  static Pose2D feetCentre(const SimulatedWorld& world);

  RunState state() const { return state_; }
  const ContactMonitor& contacts() const { return contacts_; }
  const FallDetector& fall() const { return fall_; }
  const FloorZoneMonitor& zones() const { return zones_; }
  int steps() const { return steps_; }
  /// Writes the fields this monitor knows into `r` (the status-topic fields are the node's).
  void fill(const SimulatedWorld& world, RunResult* r) const;

 private:
  Scenario scenario_;
  RunMonitorOptions options_;
  Pose2D goal_;
  ContactMonitor contacts_;
  FallDetector fall_;
  FloorZoneMonitor zones_;
  RunState state_ = RunState::kRunning;
  bool airborne_[2] = {false, false};
  double liftoff_time_[2] = {0.0, 0.0};
  int steps_ = 0;
  double rest_since_ = -1.0;
  double reached_time_ = -1.0;
  double last_run_time_ = 0.0;
};

const char* toString(RunState s);

}  // namespace sim
}  // namespace replan
