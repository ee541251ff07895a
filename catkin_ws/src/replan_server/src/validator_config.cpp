#include <cmath>

#include "replan_server/trajectory_validator.h"

namespace replan {
namespace server {

const ParameterTable<ValidatorConfig>& ValidatorConfig::parameterTable() {
  using P = ValidatorConfig;
  using R = ParameterRange;
  static const ParameterTable<P> table = {
      {"dt", &P::dt, R::closed(0.001, 0.05), "s", "the controller period"},
      {"start_margin_cycles", &P::start_margin_cycles, R::closed(1, 2000), "",
       "k0 at least this many cycles after the controller's current one"},
      {"continuity_tolerance", &P::continuity_tolerance, R::closed(1e-6, 0.5), "rad",
       "per joint at k0, against the controller's buffer"},
      {"base_continuity_tolerance", &P::base_continuity_tolerance, R::closed(1e-6, 0.5), "m",
       "free-flyer position at k0 while walking"},
      {"rest_base_continuity_tolerance", &P::rest_base_continuity_tolerance, R::closed(1e-6, 5.0), "m",
       "free-flyer position at k0 of a walk from rest (at least base_continuity_tolerance)"},
      {"base_orientation_continuity_tolerance", &P::base_orientation_continuity_tolerance, R::closed(1e-6, 0.5), "rad",
       "free-flyer orientation at k0 while walking"},
      {"rest_base_orientation_tolerance", &P::rest_base_orientation_tolerance, R::closed(1e-6, M_PI), "rad",
       "free-flyer orientation at k0 of a walk from rest (at least base_orientation_continuity_tolerance)"},
      {"limit_tolerance", &P::limit_tolerance, R::closed(0.0, 0.1), "rad", "outside the URDF limits still accepted"},
      {"rest_samples", &P::rest_samples, R::closed(2, 2000), "", "the last samples that must be at rest"},
      {"rest_joint_velocity", &P::rest_joint_velocity, R::closed(1e-6, 1.0), "rad/s",
       "largest joint speed over the last samples"},
      {"rest_com_velocity", &P::rest_com_velocity, R::closed(1e-6, 0.5), "m/s",
       "largest CoM speed over the last samples"},
      {"com_support_margin", &P::com_support_margin, R::closed(-0.1, 0.1), "m",
       "final CoM inside the feet's convex hull by at least this"},
      {"rest_sole_height_difference", &P::rest_sole_height_difference, R::closed(1e-6, 0.1), "m",
       "both soles on the same floor at the end"},
  };
  return table;
}

bool ValidatorConfig::validate(std::string* error) const {
  if (!validateTable(parameterTable(), *this, "server", error)) return false;
  auto fail = [&](const char* m) {
    *error = m;
    return false;
  };
  if (frame_id.empty()) return fail("frame_id must not be empty");
  if (rest_base_continuity_tolerance < base_continuity_tolerance)
    return fail("rest_base_continuity_tolerance must be at least base_continuity_tolerance");
  if (rest_base_orientation_tolerance < base_orientation_continuity_tolerance)
    return fail("rest_base_orientation_tolerance must be at least base_orientation_continuity_tolerance");
  if (max_samples < 2) return fail("max_samples must be at least 2");
  return true;
}

}  // namespace server
}  // namespace replan
