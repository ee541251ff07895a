#include "replan_core/gait/gait_parameters.h"

#include <cmath>
#include <sstream>

namespace replan {
namespace {

struct Field {
  const char* name;
  double GaitParameters::*member;
  double lo, hi;
  bool zero_allowed;  ///< 0 means "derive" (com_height)
};

const Field kFields[] = {
    {"dt", &GaitParameters::dt, 0.001, 0.05, false},
    {"single_support", &GaitParameters::single_support, 0.2, 5.0, false},
    {"double_support", &GaitParameters::double_support, 0.01, 5.0, false},
    {"initial_double_support", &GaitParameters::initial_double_support, 0.1, 10.0, false},
    {"final_settle", &GaitParameters::final_settle, 0.8, 10.0, false},
    {"preview_horizon", &GaitParameters::preview_horizon, 1.6, 5.0, false},
    {"com_height", &GaitParameters::com_height, 0.05, 3.0, true},
    {"default_apex_height", &GaitParameters::default_apex_height, 0.005, 1.0, false},
    {"max_apex_height", &GaitParameters::max_apex_height, 0.01, 1.0, false},
    {"slow_swing_apex", &GaitParameters::slow_swing_apex, 0.01, 1.0, true},
    {"obstacle_apex", &GaitParameters::obstacle_apex, 0.01, 1.0, true},
    {"obstacle_single_support", &GaitParameters::obstacle_single_support, 0.2, 5.0, false},
    {"obstacle_double_support", &GaitParameters::obstacle_double_support, 0.01, 5.0, false},
    {"obstacle_waist_drop", &GaitParameters::obstacle_waist_drop, 0.0, 0.3, true},
    {"obstacle_waist_ramp", &GaitParameters::obstacle_waist_ramp, 0.1, 5.0, false},
    {"obstacle_toe_pitch", &GaitParameters::obstacle_toe_pitch, 0.0, 1.0, true},
    {"max_swing_slowdown", &GaitParameters::max_swing_slowdown, 1.0, 3.0, false},
};

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

bool GaitParameters::validate(std::string* error) const {
  for (const Field& f : kFields) {
    const double v = this->*f.member;
    if (f.zero_allowed && v == 0.0) continue;
    if (!std::isfinite(v) || v < f.lo || v > f.hi) {
      if (error)
        *error = std::string("gait parameter '") + f.name + "' = " + str(v) + " outside [" + str(f.lo) + ", " +
                 str(f.hi) + "]" + (f.zero_allowed ? " (or 0)" : "");
      return false;
    }
  }
  // Phases are whole numbers of cycles: a duration that is not one would silently be rounded.
  for (const Field& f : kFields) {
    if (f.member == &GaitParameters::dt || f.member == &GaitParameters::com_height ||
        f.member == &GaitParameters::default_apex_height || f.member == &GaitParameters::max_apex_height ||
        f.member == &GaitParameters::slow_swing_apex || f.member == &GaitParameters::obstacle_apex ||
        f.member == &GaitParameters::obstacle_waist_drop || f.member == &GaitParameters::obstacle_toe_pitch ||
        f.member == &GaitParameters::max_swing_slowdown)
      continue;
    const double cycles = (this->*f.member) / dt;
    if (std::abs(cycles - std::round(cycles)) > 1e-6) {
      if (error)
        *error = std::string("gait parameter '") + f.name + "' = " + str(this->*f.member) +
                 " s is not a whole number of dt = " + str(dt) + " s cycles";
      return false;
    }
  }
  if (default_apex_height > max_apex_height) {
    if (error) *error = "gait parameter 'default_apex_height' exceeds 'max_apex_height'";
    return false;
  }
  return true;
}

bool GaitParameters::forRobot(const Robot& robot, GaitParameters* out, std::string* error) {
  GaitParameters p;
  for (const auto& kv : robot.config.gait) {
    bool known = false;
    for (const Field& f : kFields) {
      if (kv.first == f.name) {
        p.*f.member = kv.second;
        known = true;
      }
    }
    if (!known) {
      if (error) *error = robot.config.source_path + ": gait: unknown parameter '" + kv.first + "'";
      return false;
    }
  }
  if (!p.validate(error)) {
    if (error) *error = robot.config.source_path + ": " + *error;
    return false;
  }
  *out = p;
  return true;
}

}  // namespace replan
