/// @file
/// Position-controlled joints, as on a real humanoid's harmonic-drive servos: a cascaded position / velocity servo
/// per actuated joint tracking the commanded (q, q̇). The outer loop is proportional, q̇* = q̇_ref + k (q_ref − q);
/// the inner velocity loop is a joint velocity constraint (joint_velocity_constraint.h) solved implicitly with the
/// contacts, its impulse clamped to the URDF effort limit × dt. Being implicit, it is stable at any stiffness; an
/// explicit PD torque at the stiffness of a position-controlled joint is not at 1 kHz on light links.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "replan_bullet_sim/joint_velocity_constraint.h"
#include "replan_bullet_sim/simulated_humanoid.h"
#include "replan_core/common/parameter_table.h"

namespace replan {
namespace sim {

struct ServoOptions {
  double position_gain = 100.0;     ///< 1/s: position error → velocity command (time constant 1/k)
  double max_velocity_scale = 1.0;  ///< velocity command clamp, × the URDF velocity limit (0 = no clamp)
  /// s: between two commands (5 ms apart) the position target moves on with the feed-forward velocity, up to this
  /// long after the last command, so the servo does not lag half a control period behind a moving reference.
  double extrapolation_horizon = 0.01;
  /// The ranges of the table, and position_gain * time_step <= 0.5.
  bool validate(double time_step, std::string* error) const;
  static const ParameterTable<ServoOptions>& parameterTable();
};

class PdMotors {
 public:
  PdMotors() = default;
  ~PdMotors();
  PdMotors(const PdMotors&) = delete;
  PdMotors& operator=(const PdMotors&) = delete;

  /// Creates one motor per actuated joint of `humanoid` that is not welded, in `world`; targets start at the current
  /// joint positions.
  void configure(SimulatedHumanoid* humanoid, btMultiBodyDynamicsWorld* world, double time_step,
                 const ServoOptions& options);
  const ServoOptions& options() const { return options_; }

  /// New targets; sizes must equal the number of actuated joints, values be finite and welded joints be at their weld
  /// with zero velocity (SimulatedHumanoid::weldViolation); false otherwise, the targets unchanged. `age` (s, >= 0) is
  /// how long ago the command was meant to act (its stamp): the target starts that far along its feed-forward
  /// velocity, so that a command's delivery delay does not become a jump of the target. Real-time safe.
  bool setTargets(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double age = 0.0);
  const Eigen::VectorXd& targetPositions() const { return q_ref_; }
  const Eigen::VectorXd& targetVelocities() const { return qd_ref_; }

  /// Sets the motors' velocity commands from the current joint state, before a physics step. Real-time safe.
  void apply();
  /// Reads the torques the solver applied, after a physics step. Real-time safe.
  void readTorques();
  /// Joint torques of the last step (N m), |τ| ≤ effort limit; 0 for a welded joint (no servo holds it).
  const Eigen::VectorXd& torques() const { return tau_; }
  /// Physics steps × joints whose torque reached the effort limit.
  uint64_t saturations() const { return saturations_.load(std::memory_order_relaxed); }

 private:
  void release();
  SimulatedHumanoid* humanoid_ = nullptr;
  btMultiBodyDynamicsWorld* world_ = nullptr;
  double time_step_ = 0.001;
  ServoOptions options_;
  std::vector<std::unique_ptr<JointVelocityConstraint>> motors_;  ///< by q_index; nullptr for a welded joint
  Eigen::VectorXd q_ref_, qd_ref_, tau_, q_, qd_, velocity_limit_;
  double since_command_ = 0.0;
  std::atomic<uint64_t> saturations_{0};
};

}  // namespace sim
}  // namespace replan
