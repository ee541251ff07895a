#include "replan_bullet_sim/joint_velocity_constraint.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

namespace replan {
namespace sim {

JointVelocityConstraint::JointVelocityConstraint(btMultiBody* body, int link, btScalar max_impulse)
    : btMultiBodyConstraint(body, nullptr, link, -1, 1, true, MULTIBODY_CONSTRAINT_1DOF_JOINT_MOTOR) {
  m_maxAppliedImpulse = max_impulse;
}

void JointVelocityConstraint::finalizeMultiDof() {
  allocateJacobiansMultiDof();  // zero-filled
  jacobianA(0)[6 + m_bodyA->getLink(m_linkA).m_dofOffset] = 1;
  m_numDofsFinalized = m_jacSizeBoth;
}

int JointVelocityConstraint::getIslandIdA() const {
  // A link without collision geometry (JVRC-1's hip and ankle links between two joints) has no collider: take the
  // nearest ancestor's, the multibody's links all share one island. With none, the solver would skip this row.
  const btMultiBodyLinkCollider* collider = nullptr;
  for (int link = m_linkA; !collider; link = m_bodyA->getParent(link)) {
    collider = link < 0 ? m_bodyA->getBaseCollider() : m_bodyA->getLink(link).m_collider;
    if (link < 0) break;
  }
  return collider ? collider->getIslandTag() : -1;
}

void JointVelocityConstraint::createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                                                   const btContactSolverInfo& info) {
  if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
  // The other side is the solver's fixed body (zero velocity, infinite mass); the solver creates it for every island
  // that holds a multibody link, so it exists whenever this row is built.
  if (m_maxAppliedImpulse == 0.0 || data.m_fixedBodyId < 0) return;
  btMultiBodySolverConstraint& row = rows.expandNonInitializing();
  row.m_solverBodyIdA = data.m_fixedBodyId;
  row.m_solverBodyIdB = data.m_fixedBodyId;
  row.m_angularComponentA.setZero();
  row.m_angularComponentB.setZero();
  // btMultiBodyJointMotor's right-hand side with kp = 0, kd = 1, written the same way so the result is the same.
  const btScalar current_velocity = m_bodyA->getJointVelMultiDof(m_linkA)[0];
  const btScalar rhs = current_velocity + (desired_velocity_ - current_velocity);
  const btVector3 zero(0, 0, 0);
  fillMultiBodyConstraint(row, data, jacobianA(0), nullptr, zero, zero, zero, zero, 0.0, info, -m_maxAppliedImpulse,
                          m_maxAppliedImpulse, false, 1, false, rhs);
  row.m_orgConstraint = this;
  row.m_orgDofIndex = 0;
  const btMultibodyLink& link = m_bodyA->getLink(m_linkA);
  row.m_contactNormal1.setZero();
  row.m_contactNormal2.setZero();
  if (link.m_jointType == btMultibodyLink::ePrismatic) {
    const btVector3 axis = quatRotate(link.m_cachedWorldTransform.getRotation(), link.m_axes[0].m_bottomVec);
    row.m_contactNormal1 = axis;
    row.m_contactNormal2 = -axis;
    row.m_relpos1CrossNormal.setZero();
    row.m_relpos2CrossNormal.setZero();
  } else {
    const btVector3 axis = quatRotate(link.m_cachedWorldTransform.getRotation(), link.m_axes[0].m_topVec);
    row.m_relpos1CrossNormal = axis;
    row.m_relpos2CrossNormal = -axis;
  }
}

}  // namespace sim
}  // namespace replan
