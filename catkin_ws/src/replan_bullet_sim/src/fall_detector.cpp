#include "replan_bullet_sim/fall_detector.h"

#include <cmath>
#include <cstdio>

namespace replan {
namespace sim {

bool FallOptions::validate(std::string* error) const {
  if (!(min_waist_height >= 0.0 && min_waist_height < 5.0)) {
    if (error) *error = "fall.min_waist_height must be in [0, 5) m";
    return false;
  }
  if (!(max_tilt > 0.0 && max_tilt < M_PI)) {
    if (error) *error = "fall.max_tilt must be in (0, pi) rad";
    return false;
  }
  return true;
}

double FallDetector::tilt(const Eigen::Isometry3d& base) {
  return std::acos(std::max(-1.0, std::min(1.0, base.linear()(2, 2))));
}

bool FallDetector::update(double t, const Eigen::Isometry3d& base) {
  if (fallen_) return true;
  const double z = base.translation().z();
  const double tilt_angle = tilt(base);
  char buf[96];
  if (!(z >= options_.min_waist_height)) {
    std::snprintf(buf, sizeof(buf), "waist height %.3f m < %.3f m", z, options_.min_waist_height);
  } else if (!(tilt_angle <= options_.max_tilt)) {
    std::snprintf(buf, sizeof(buf), "tilt %.3f rad > %.3f rad", tilt_angle, options_.max_tilt);
  } else {
    return false;
  }
  // Not real-time safe only here, once: the latched reason is formatted when the fall happens.
  fallen_ = true;
  fall_time_ = t;
  reason_ = buf;
  return true;
}

}  // namespace sim
}  // namespace replan
