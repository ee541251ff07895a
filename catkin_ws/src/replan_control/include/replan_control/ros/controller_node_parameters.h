/// @file
/// The controller node's own parameters, beside the loop's ControlLoopConfig it also reads.
#pragma once

#include <cmath>

#include "replan_core/common/parameter_table.h"

namespace replan {
namespace control {

struct ControllerNodeParameters {
  double start_x = 0.0;               ///< m, feet centre where the robot stands at the start (map frame)
  double start_y = 0.0;               ///< m
  double start_yaw = 0.0;             ///< rad
  double state_rate = 5.0;            ///< Hz, controller/state and /diagnostics
  double sim_connect_timeout = 30.0;  ///< s waited for a subscriber of joint_command before the loop starts

  static const ParameterTable<ControllerNodeParameters>& parameterTable() {
    using P = ControllerNodeParameters;
    using R = ParameterRange;
    static const ParameterTable<P> table = {
        {"start_x", &P::start_x, R::closed(-1e4, 1e4), "m", "feet centre at the start (map frame)"},
        {"start_y", &P::start_y, R::closed(-1e4, 1e4), "m", "feet centre at the start (map frame)"},
        {"start_yaw", &P::start_yaw, R::closed(-M_PI, M_PI), "rad", "heading at the start"},
        {"state_rate", &P::state_rate, R::closed(0.1, 50.0), "Hz", "controller/state and /diagnostics"},
        {"sim_connect_timeout", &P::sim_connect_timeout, R::closed(0.0, 600.0), "s",
         "waited for a subscriber of joint_command before the loop starts anyway"},
    };
    return table;
  }
};

}  // namespace control
}  // namespace replan
