/// @file
/// Base-attitude feedback on the ankles of the feet in contact: the ankle strategy of a position-controlled
/// humanoid. When the measured waist is tilted by e (roll/pitch, world) away from the reference, the ankle joints of
/// each loaded foot turn so that the sole rotates relative to the base by k·e + d·ω, which rights the body about the
/// foot. The two ankle joints of a chain (its last two) are solved from the chain's angular Jacobian, so no joint
/// order or axis sign is assumed. Yaw is left alone: the ankles cannot correct it.
///
/// It lives in the simulator package until replan_control's Stabilizer interface reaches this branch; its law takes
/// plain inputs so that a control::Stabilizer adapter is a thin wrapper.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "replan_core/model/robot_config.h"

namespace replan {

struct LowerBodySample;

namespace sim {

struct FootForces;

struct AnkleStabilizerOptions {
  double attitude_gain = 0.8;      ///< sole rotation per rad of waist tilt error
  double rate_gain = 0.03;         ///< s: sole rotation per rad/s of waist tilt rate
  double max_correction = 0.12;    ///< rad, per ankle joint
  double min_normal_force = 60.0;  ///< N: feet bearing less are in the air and left alone
  bool validate(std::string* error) const;
};

class AnkleStabilizer {
 public:
  AnkleStabilizer(const Robot& robot, const AnkleStabilizerOptions& options);

  /// Corrects the 12 leg joints (left chain then right chain, φ_lower order) in place. `reference_base` and
  /// `measured_base` are world orientations of the base link, `angular_velocity` the measured one (world).
  /// Real-time safe.
  void correct(const Eigen::Quaterniond& reference_base, const Eigen::Quaterniond& measured_base,
               const Eigen::Vector3d& angular_velocity, const double normal_force[2], double leg_q[12]) const;

  /// Convenience for the simulator's tests: corrects the full actuated-joint vector `q` (RobotModel order).
  void correct(const LowerBodySample& reference, const Eigen::Isometry3d& measured_base,
               const Eigen::Vector3d& angular_velocity, const FootForces& forces, Eigen::VectorXd* q) const;

 private:
  const Robot& robot_;
  AnkleStabilizerOptions options_;
};

}  // namespace sim
}  // namespace replan
