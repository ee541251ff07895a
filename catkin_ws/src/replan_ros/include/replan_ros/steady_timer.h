/// @file
/// The one way nodes run periodic work: a timer on the steady clock.
#pragma once

#include <ros/node_handle.h>
#include <ros/steady_timer.h>

#include <functional>

namespace replan {

/// A timer on the steady (wall) clock calling `callback` every `period_s` seconds (once with `oneshot`). Nodes use it
/// instead of ros::Timer: under use_sim_time (lockstep), roscpp's ros::Timer thread polls the simulated clock every
/// 1 ms for as long as the node lives (ros/timer_manager.h), about 1000 wake-ups a second per node for nothing. The
/// nodes' periodic work (status, diagnostics, replanning ticks) is paced by the machine, not by the simulation.
ros::SteadyTimer createSteadyTimer(ros::NodeHandle& nh, double period_s, const std::function<void()>& callback,
                                   bool oneshot = false, bool autostart = true);

}  // namespace replan
