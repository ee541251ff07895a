/// @file
/// The server node's own parameters, beside the validator's ValidatorConfig it also reads.
#pragma once

#include "replan_core/common/parameter_table.h"

namespace replan {
namespace server {

struct ServerNodeParameters {
  double buffer_duration = 120.0;        ///< s, the controller's buffer: the longest trajectory accepted
  double footstep_marker_height = 0.01;  ///< m, thickness of the footstep markers

  static const ParameterTable<ServerNodeParameters>& parameterTable() {
    using P = ServerNodeParameters;
    using R = ParameterRange;
    static const ParameterTable<P> table = {
        {"buffer_duration", &P::buffer_duration, R::closed(1.0, 600.0), "s",
         "the controller's buffer: the longest trajectory accepted"},
        {"footstep_marker_height", &P::footstep_marker_height, R::closed(0.001, 0.2), "m",
         "thickness of the footstep markers"},
    };
    return table;
  }
};

}  // namespace server
}  // namespace replan
