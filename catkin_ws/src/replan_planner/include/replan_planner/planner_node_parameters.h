/// @file
/// The planner node's own parameters (the map, its rates, tolerances and tf), beside the core's PlannerParameters,
/// ReplannerParameters and MeasuredStanceParameters it also reads.
#pragma once

#include <cmath>

#include "replan_core/common/parameter_table.h"

namespace replan {

struct PlannerNodeParameters {
  double resolution = 0.02;              ///< m, OctoMap cell
  double update_rate = 5.0;              ///< Hz, periodic revalidation and replanning
  double marker_rate = 2.0;              ///< Hz, occupied-cell markers at most
  double max_cloud_rate = 5.0;           ///< Hz, point clouds integrated at most
  double teleport_distance = 1.0;        ///< m, an obstacle moving farther in one frame is reported as teleported
  double goal_tolerance_xy = 0.10;       ///< m, when a goal says 0
  double goal_tolerance_yaw = 0.15;      ///< rad, when a goal says 0
  double measured_stance_max_age = 0.5;  ///< s, older soles' transforms are not a measurement
  bool measured_stance = true;           ///< false: plan from the model's feet only
  bool preempt_searches = true;          ///< an obstacle frame that changes something ends the optional searches
  /// Obstacles estimated moving are checked where they will be (space and time), not in the map where they are now.
  bool motion_prediction = true;
  double motion_horizon = 2.0;  ///< s, a new step is kept clear of where a moving obstacle may be within this

  static const ParameterTable<PlannerNodeParameters>& parameterTable() {
    using P = PlannerNodeParameters;
    using R = ParameterRange;
    static const ParameterTable<P> table = {
        {"resolution", &P::resolution, R::closed(0.005, 0.2), "m", "OctoMap cell"},
        {"update_rate", &P::update_rate, R::closed(0.5, 100.0), "Hz", "periodic revalidation and replanning"},
        {"marker_rate", &P::marker_rate, R::closed(0.1, 30.0), "Hz", "occupied-cell markers at most"},
        {"max_cloud_rate", &P::max_cloud_rate, R::closed(0.1, 100.0), "Hz", "point clouds integrated at most"},
        {"teleport_distance", &P::teleport_distance, R::closed(0.05, 100.0), "m",
         "an obstacle moving farther in one frame is reported as teleported"},
        {"goal_tolerance_xy", &P::goal_tolerance_xy, R::closed(0.01, 2.0), "m", "goal tolerance when a goal says 0"},
        {"goal_tolerance_yaw", &P::goal_tolerance_yaw, R::closed(0.01, M_PI), "rad",
         "goal tolerance when a goal says 0"},
        {"measured_stance_max_age", &P::measured_stance_max_age, R::closed(0.01, 10.0), "s",
         "older soles' transforms are not a measurement"},
        {"measured_stance", &P::measured_stance, R(), "", "false: plan from the model's feet only, no tf"},
        {"preempt_searches", &P::preempt_searches, R(), "",
         "an obstacle frame that changes something ends the optional searches"},
        {"motion_prediction", &P::motion_prediction, R(), "",
         "obstacles estimated moving are checked where they will be, in space and time, not in the map"},
        {"motion_horizon", &P::motion_horizon, R::closed(0.0, 30.0), "s",
         "a newly planned step is kept clear of where a moving obstacle may be within this"},
    };
    return table;
  }
};

}  // namespace replan
