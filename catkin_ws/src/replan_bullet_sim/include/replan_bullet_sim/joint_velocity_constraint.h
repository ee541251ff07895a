/// @file
/// A joint velocity motor of one multibody joint: one solver row driving the joint velocity to a target, its
/// impulse clamped to ± a maximum. It solves the same row as btMultiBodyJointMotor (kp = 0, kd = 1), but on body A
/// only: btMultiBodyJointMotor names the same multibody as body B with a zero Jacobian, which doubles the
/// row's set-up (a second articulated-body pass per row and step) and the work of every solver iteration on it,
/// for a zero contribution.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>

namespace replan {
namespace sim {

class JointVelocityConstraint : public btMultiBodyConstraint {
 public:
  /// `link`: multibody link whose (single-dof) parent joint is driven; `max_impulse`: N m s per step (> 0).
  JointVelocityConstraint(btMultiBody* body, int link, btScalar max_impulse);

  /// rad/s (m/s for a prismatic joint). Real-time safe.
  void setVelocityTarget(btScalar velocity) { desired_velocity_ = velocity; }

  void finalizeMultiDof() override;
  int getIslandIdA() const override;
  int getIslandIdB() const override { return -1; }
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;
  void debugDraw(btIDebugDraw*) override {}

 private:
  btScalar desired_velocity_ = 0.0;
};

}  // namespace sim
}  // namespace replan
