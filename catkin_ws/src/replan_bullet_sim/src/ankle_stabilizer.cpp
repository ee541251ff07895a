#include "replan_bullet_sim/ankle_stabilizer.h"

#include <cmath>

#include "replan_bullet_sim/simulated_world.h"
#include "replan_core/gait/lower_body_trajectory.h"

namespace replan {
namespace sim {

bool AnkleStabilizerOptions::validate(std::string* error) const {
  if (!(attitude_gain >= 0.0 && attitude_gain <= 3.0) || !(rate_gain >= 0.0 && rate_gain <= 0.5)) {
    if (error) *error = "stabilizer gains out of range (attitude_gain [0, 3], rate_gain [0, 0.5] s)";
    return false;
  }
  if (!(max_correction >= 0.0 && max_correction <= 0.5) || !(min_normal_force >= 0.0)) {
    if (error) *error = "stabilizer max_correction must be in [0, 0.5] rad and min_normal_force >= 0";
    return false;
  }
  return true;
}

AnkleStabilizer::AnkleStabilizer(const Robot& robot, const AnkleStabilizerOptions& options)
    : robot_(robot), options_(options) {}

void AnkleStabilizer::correct(const Eigen::Quaterniond& reference_base, const Eigen::Quaterniond& measured_base,
                              const Eigen::Vector3d& angular_velocity, const double normal_force[2],
                              double leg_q[12]) const {
  // Tilt error and rate in the world, without their vertical (yaw) parts.
  const Eigen::AngleAxisd err(measured_base * reference_base.conjugate());
  Eigen::Vector3d e = err.angle() * err.axis();
  if (!e.allFinite()) return;
  Eigen::Vector3d w = angular_velocity;
  e.z() = 0.0;
  w.z() = 0.0;
  // Rotating the base by -e about a flat foot means rotating the sole by +e relative to the base (base frame).
  const Eigen::Vector3d wanted = measured_base.conjugate() * (options_.attitude_gain * e + options_.rate_gain * w);
  for (int s = 0; s < 2; ++s) {
    if (!(normal_force[s] >= options_.min_normal_force)) continue;
    const LegChain& leg = robot_.legs[s];
    Vector6d q;
    for (int i = 0; i < 6; ++i) q[i] = leg_q[6 * s + i];
    Matrix6d jac;
    leg.forward(q, &jac);
    const Eigen::Matrix<double, 3, 2> ja = jac.block<3, 2>(3, 4);  // angular rows, the two ankle joints
    const Eigen::Vector2d dq =
        (ja.transpose() * ja + 1e-6 * Eigen::Matrix2d::Identity()).ldlt().solve(ja.transpose() * wanted);
    for (int i = 0; i < 2; ++i) {
      const int j = 6 * s + 4 + i;
      const double c = std::max(-options_.max_correction, std::min(options_.max_correction, dq[i]));
      leg_q[j] = std::max(leg.lower()[4 + i], std::min(leg.upper()[4 + i], leg_q[j] + c));
    }
  }
}

void AnkleStabilizer::correct(const LowerBodySample& reference, const Eigen::Isometry3d& measured_base,
                              const Eigen::Vector3d& angular_velocity, const FootForces& forces,
                              Eigen::VectorXd* q) const {
  double leg_q[12];
  for (int s = 0; s < 2; ++s) {
    for (int i = 0; i < 6; ++i) leg_q[6 * s + i] = (*q)[robot_.legs[s].qIndices()[i]];
  }
  correct(Eigen::Quaterniond(reference.base.linear()), Eigen::Quaterniond(measured_base.linear()), angular_velocity,
          forces.normal_force, leg_q);
  for (int s = 0; s < 2; ++s) {
    for (int i = 0; i < 6; ++i) (*q)[robot_.legs[s].qIndices()[i]] = leg_q[6 * s + i];
  }
}

}  // namespace sim
}  // namespace replan
