/// @file
/// Smooth scalar profiles shared by the ZMP reference and the swing-foot trajectories.
#pragma once

#include <algorithm>

namespace replan {

/// Quintic "minimum-jerk" step from 0 to 1 on tau in [0, 1], clamped outside: zero velocity and acceleration at
/// both ends, so that pieces joined with it are continuous up to the acceleration. Real-time safe.
inline double quinticStep(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}

/// d quinticStep / d tau. Real-time safe.
inline double quinticStepRate(double tau) {
  if (tau <= 0.0 || tau >= 1.0) return 0.0;
  const double a = tau * (1.0 - tau);
  return 30.0 * a * a;
}

/// d² quinticStep / d tau². Real-time safe.
inline double quinticStepAccel(double tau) {
  if (tau <= 0.0 || tau >= 1.0) return 0.0;
  return 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau);
}

}  // namespace replan
