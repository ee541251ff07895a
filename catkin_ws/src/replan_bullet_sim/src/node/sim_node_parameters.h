// The simulator node's own parameters (pacing and what it publishes), beside the option structs of the simulation
// library it also reads (MocapOptions as ~mocap/*, DepthCameraOptions as ~camera/*).
#pragma once

#include <cmath>

#include "replan_core/common/parameter_table.h"

namespace replan {
namespace sim {

struct SimNodeParameters {
  bool lockstep = false;                   ///< publish /clock and wait for the controller's command every 5 ms
  double lockstep_timeout = 1.0;           ///< wall s to wait for a command before advancing anyway
  double lockstep_startup_timeout = 30.0;  ///< wall s a connected controller has for its first command
  double lockstep_speed = 1.0;             ///< at most this times real time; 0 = as fast as the controller answers
  /// Hz of /clock in lockstep, at control boundaries: the time base of every node but the controller, whose loop
  /// ticks on the measured state of each boundary. Each tick costs every node two wake-ups (roscpp's poll thread and
  /// its clock thread); 10 ms of resolution is finer than any timing a node other than the controller keeps.
  double clock_rate = 100.0;
  /// Hz of /clock_display, the simulated clock for the nodes that only draw (lockstep): a rospy node following the
  /// 200 Hz /clock wakes two threads at every tick, which cost it several % of a core.
  double display_clock_rate = 20.0;
  /// Hz of /joint_states and the base's /tf (robot_state_publisher follows): for rviz, the recorder and tf users,
  /// not for control (the controller has measured_state at every boundary). Each /tf message costs every tf reader.
  double joint_state_rate = 50.0;
  /// SCHED_FIFO priority of the physics thread on the wall clock; 0 = do not ask. Below the controller's (80): the
  /// world must keep real time like the robot it stands for, or the walk it plays lags the controller's clock.
  int realtime_priority = 70;
  bool wait_for_start = true;                ///< hold the robot until the start signal
  bool publish_goal = true;                  ///< the scenario's goal and its changes on goal
  bool publish_floor_zones = true;           ///< the scenario's floor zones on floor_zones (latched)
  bool shutdown_on_end = true;               ///< exit 1 s after the run ends
  bool publish_sole_tf = false;              ///< the soles' frames from the simulation itself
  double fall_min_waist_height_ratio = 0.6;  ///< of the standing waist height: lower is a fall
  double fall_max_tilt = 0.6;                ///< rad between the base z axis and the vertical: more is a fall

  static const ParameterTable<SimNodeParameters>& parameterTable() {
    using P = SimNodeParameters;
    using R = ParameterRange;
    static const ParameterTable<P> table = {
        {"lockstep", &P::lockstep, R(), "", "publish /clock and wait for the controller's command every 5 ms"},
        {"lockstep_timeout", &P::lockstep_timeout, R::openClosed(0.0, 60.0), "s",
         "of wall time to wait for a command before advancing anyway"},
        {"lockstep_startup_timeout", &P::lockstep_startup_timeout, R::openClosed(0.0, 600.0), "s",
         "of wall time a connected controller has for its first command"},
        {"lockstep_speed", &P::lockstep_speed, R::closed(0.0, 100.0), "",
         "at most this times real time (0: as fast as the controller answers)"},
        {"clock_rate", &P::clock_rate, R::closed(1.0, 200.0), "Hz",
         "of /clock in lockstep, at control boundaries (the controller ticks on the measured state of each one)"},
        {"display_clock_rate", &P::display_clock_rate, R::closed(1.0, 200.0), "Hz",
         "of /clock_display, the simulated clock at a rate for the nodes that only draw (lockstep)"},
        {"joint_state_rate", &P::joint_state_rate, R::closed(1.0, 1000.0), "Hz",
         "of /joint_states and the base's /tf (robot_state_publisher follows), at most the physics rate"},
        {"realtime_priority", &P::realtime_priority, R::closed(0, 99), "",
         "SCHED_FIFO priority of the physics thread on the wall clock, below the controller's (0: do not ask)"},
        {"wait_for_start", &P::wait_for_start, R(), "", "hold the robot until the start signal"},
        {"publish_goal", &P::publish_goal, R(), "", "the scenario's goal and its changes on goal"},
        {"publish_floor_zones", &P::publish_floor_zones, R(), "", "the scenario's floor zones on floor_zones"},
        {"shutdown_on_end", &P::shutdown_on_end, R(), "", "exit 1 s after the run ends"},
        {"publish_sole_tf", &P::publish_sole_tf, R(), "", "the soles' frames from the simulation itself"},
        {"fall/min_waist_height_ratio", &P::fall_min_waist_height_ratio, R::closed(0.0, 2.0), "",
         "of the standing waist height: a lower waist is a fall"},
        {"fall/max_tilt", &P::fall_max_tilt, R{0.0, M_PI, true, true}, "rad",
         "between the base z axis and the vertical: more is a fall"},
    };
    return table;
  }
};

}  // namespace sim
}  // namespace replan
