#include "replan_bullet_sim/joint_row_solver.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>

#include <initializer_list>

// The helpers below are inline: in a shared library (-fPIC) GCC does not inline an interposable function, and these
// run some thousand times a step.

namespace replan {
namespace sim {

btScalar JointRowSolver::solveGroupCacheFriendlySetup(btCollisionObject** bodies, int num_bodies,
                                                      btPersistentManifold** manifolds, int num_manifolds,
                                                      btTypedConstraint** constraints, int num_constraints,
                                                      const btContactSolverInfo& info, btIDebugDraw* debug_drawer) {
  const btScalar r = btMultiBodyConstraintSolver::solveGroupCacheFriendlySetup(
      bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info, debug_drawer);
  const int n = m_multiBodyNonContactConstraints.size();
  joint_index_.resizeNoInitialize(n);
  for (int i = 0; i < n; ++i) joint_index_[i] = jointIndex(m_multiBodyNonContactConstraints[i]);
  return r;
}

int JointRowSolver::jointIndex(const btMultiBodySolverConstraint& row) const {
  if (!row.m_multiBodyA) return -1;
  // Body B must add exact zeros: none, the fixed body (which never moves), or a zero Jacobian and response (Bullet's
  // joint limits name their own multibody as B).
  if (row.m_multiBodyB) {
    const int ndof_b = row.m_multiBodyB->getNumDofs() + 6;
    for (int i = 0; i < ndof_b; ++i) {
      if (m_data.m_jacobians[row.m_jacBindex + i] != 0.0 ||
          m_data.m_deltaVelocitiesUnitImpulse[row.m_jacBindex + i] != 0.0)
        return -1;
    }
  } else if (row.m_solverBodyIdB >= 0 && row.m_solverBodyIdB != m_fixedBodyId) {
    return -1;
  }
  const int ndof_a = row.m_multiBodyA->getNumDofs() + 6;
  int k = -1;
  for (int i = 0; i < ndof_a; ++i) {
    if (m_data.m_jacobians[row.m_jacAindex + i] == 0.0) continue;
    if (k >= 0) return -1;
    k = i;
  }
  return k;
}

inline void JointRowSolver::addResponse(btMultiBody* body, int jac_index, int delta_index, btScalar impulse) {
  // applyDeltaVee and btMultiBody::applyDeltaVeeMultiDof2 in one loop: the solver's delta velocities and the
  // multibody's own accumulator (only readable through a const accessor; the multibody is not const).
  const btScalar* __restrict__ response = &m_data.m_deltaVelocitiesUnitImpulse[jac_index];
  btScalar* __restrict__ solver_delta = &m_data.m_deltaVelocities[delta_index];
  btScalar* __restrict__ body_delta = const_cast<btScalar*>(body->getDeltaVelocityVector());
  const int ndof = body->getNumDofs() + 6;
  for (int i = 0; i < ndof; ++i) {
    const btScalar dv = response[i] * impulse;
    solver_delta[i] += dv;
    body_delta[i] += dv;
  }
}

inline void JointRowSolver::applySide(btMultiBody* body, int jac_index, int delta_index, int solver_body,
                                      const btVector3& normal, const btVector3& angular, btScalar impulse) {
  if (body) {
    addResponse(body, jac_index, delta_index, impulse);
  } else if (solver_body >= 0) {
    btSolverBody& s = m_tmpSolverBodyPool[solver_body];
    s.internalApplyImpulse(normal * s.internalGetInvMass(), angular, impulse);
  }
}

inline void JointRowSolver::applyImpulse(const btMultiBodySolverConstraint& c, btScalar impulse) {
  applySide(c.m_multiBodyA, c.m_jacAindex, c.m_deltaVelAindex, c.m_solverBodyIdA, c.m_contactNormal1,
            c.m_angularComponentA, impulse);
  applySide(c.m_multiBodyB, c.m_jacBindex, c.m_deltaVelBindex, c.m_solverBodyIdB, c.m_contactNormal2,
            c.m_angularComponentB, impulse);
}

// One body's J·Δv of a row, as Bullet sums it: over the multibody's degrees of freedom, or a solver body's velocity.
inline btScalar JointRowSolver::sideDot(const btMultiBody* body, int jac_index, int delta_index, int solver_body,
                                        const btVector3& normal, const btVector3& relpos_cross_normal) {
  btScalar dot = 0;
  if (body) {
    const int ndof = body->getNumDofs() + 6;
    for (int i = 0; i < ndof; ++i) dot += m_data.m_jacobians[jac_index + i] * m_data.m_deltaVelocities[delta_index + i];
  } else if (solver_body >= 0) {
    btSolverBody& s = m_tmpSolverBodyPool[solver_body];
    dot +=
        normal.dot(s.internalGetDeltaLinearVelocity()) + relpos_cross_normal.dot(s.internalGetDeltaAngularVelocity());
  }
  return dot;
}

// The unclamped impulse change of a row, as btMultiBodyConstraintSolver::resolveSingleConstraintRowGeneric computes
// it (the same operations in the same order).
inline btScalar JointRowSolver::unclampedDelta(const btMultiBodySolverConstraint& c) {
  btScalar delta = c.m_rhs - btScalar(c.m_appliedImpulse) * c.m_cfm;
  const btScalar dot_a = sideDot(c.m_multiBodyA, c.m_jacAindex, c.m_deltaVelAindex, c.m_solverBodyIdA,
                                 c.m_contactNormal1, c.m_relpos1CrossNormal);
  const btScalar dot_b = sideDot(c.m_multiBodyB, c.m_jacBindex, c.m_deltaVelBindex, c.m_solverBodyIdB,
                                 c.m_contactNormal2, c.m_relpos2CrossNormal);
  delta -= dot_a * c.m_jacDiagABInv;
  delta -= dot_b * c.m_jacDiagABInv;
  return delta;
}

// Clamps the row's accumulated impulse to its limits; returns the impulse change applied.
inline btScalar JointRowSolver::clampImpulse(const btMultiBodySolverConstraint& c, btScalar delta) {
  const btScalar sum = btScalar(c.m_appliedImpulse) + delta;
  if (sum < c.m_lowerLimit) {
    delta = c.m_lowerLimit - c.m_appliedImpulse;
    c.m_appliedImpulse = c.m_lowerLimit;
  } else if (sum > c.m_upperLimit) {
    delta = c.m_upperLimit - c.m_appliedImpulse;
    c.m_appliedImpulse = c.m_upperLimit;
  } else {
    c.m_appliedImpulse = sum;
  }
  return delta;
}

inline btScalar JointRowSolver::resolveRow(const btMultiBodySolverConstraint& c) {
  const btScalar delta = clampImpulse(c, unclampedDelta(c));
  applyImpulse(c, delta);
  return delta / c.m_jacDiagABInv;
}

// btMultiBodyConstraintSolver::resolveSingleConstraintRowGeneric for a row whose Jacobian is zero but at k.
inline btScalar JointRowSolver::resolveJointRow(const btMultiBodySolverConstraint& c, int k) {
  btScalar delta_impulse = c.m_rhs - btScalar(c.m_appliedImpulse) * c.m_cfm;
  const btScalar dot = m_data.m_jacobians[c.m_jacAindex + k] * m_data.m_deltaVelocities[c.m_deltaVelAindex + k];
  delta_impulse -= dot * c.m_jacDiagABInv;
  delta_impulse = clampImpulse(c, delta_impulse);
  addResponse(c.m_multiBodyA, c.m_jacAindex, c.m_deltaVelAindex, delta_impulse);
  return delta_impulse / c.m_jacDiagABInv;
}

// btMultiBodyConstraintSolver::resolveConeFrictionConstraintRows: the two friction rows of a contact point, their
// impulse clipped to the friction ellipse together.
inline btScalar JointRowSolver::resolveFrictionPair(const btMultiBodySolverConstraint& a,
                                                    const btMultiBodySolverConstraint& b) {
  btScalar delta_b = unclampedDelta(b);
  const btScalar sum_b = btScalar(b.m_appliedImpulse) + delta_b;
  btScalar delta_a = unclampedDelta(a);
  const btScalar sum_a = btScalar(a.m_appliedImpulse) + delta_a;
  if (sum_a * sum_a + sum_b * sum_b >= a.m_lowerLimit * b.m_lowerLimit) {
    const btScalar angle = btAtan2(sum_a, sum_b);
    const btScalar clip_a = btFabs(a.m_lowerLimit * btSin(angle));
    const btScalar clip_b = btFabs(b.m_lowerLimit * btCos(angle));
    delta_a = clampCone(a, sum_a, clip_a, delta_a);
    delta_b = clampCone(b, sum_b, clip_b, delta_b);
  } else {
    a.m_appliedImpulse = sum_a;
    b.m_appliedImpulse = sum_b;
  }
  applyImpulse(a, delta_a);
  applyImpulse(b, delta_b);
  return delta_a / a.m_jacDiagABInv + delta_b / b.m_jacDiagABInv;
}

inline btScalar JointRowSolver::clampCone(const btMultiBodySolverConstraint& c, btScalar sum, btScalar clip,
                                          btScalar delta) {
  if (sum < -clip) {
    delta = -clip - c.m_appliedImpulse;
    c.m_appliedImpulse = -clip;
  } else if (sum > clip) {
    delta = clip - c.m_appliedImpulse;
    c.m_appliedImpulse = clip;
  } else {
    c.m_appliedImpulse = sum;
  }
  return delta;
}

btScalar JointRowSolver::solveNonContactRows(int iteration, const btContactSolverInfo& info) {
  // The non-contact rows as Bullet orders them.
  const int n = m_multiBodyNonContactConstraints.size();
  btScalar residual = 0;
  for (int inner = 0; inner < info.m_numNonContactInnerIterations; ++inner) {
    residual = 0;
    for (int j = 0; j < n; ++j) {
      const int index = iteration & 1 ? j : n - 1 - j;
      btMultiBodySolverConstraint& row = m_multiBodyNonContactConstraints[index];
      const int k = joint_index_[index];
      const btScalar r = k >= 0 ? resolveJointRow(row, k) : resolveSingleConstraintRowGeneric(row);
      residual = btMax(residual, r * r);
      if (row.m_multiBodyA) row.m_multiBodyA->setPosUpdated(false);
      if (row.m_multiBodyB) row.m_multiBodyB->setPosUpdated(false);
    }
  }
  return residual;
}

// btMultiBodyConstraintSolver::solveSingleIteration's contact part with implicit cone friction and neither spinning
// nor torsional friction: the normal rows, then the friction pairs.
btScalar JointRowSolver::solveContactRows(int iteration, const btContactSolverInfo& info) {
  btScalar residual = 0;
  const bool solve = iteration < info.m_numIterations;
  for (int j = 0; j < m_multiBodyNormalContactConstraints.size(); ++j) {
    btMultiBodySolverConstraint& row = m_multiBodyNormalContactConstraints[j];
    const btScalar r = solve ? resolveRow(row) : btScalar(0);
    residual = btMax(residual, r * r);
    if (row.m_multiBodyA) row.m_multiBodyA->setPosUpdated(false);
    if (row.m_multiBodyB) row.m_multiBodyB->setPosUpdated(false);
  }
  if (!solve) return residual;
  for (int j = 0; j + 1 < m_multiBodyFrictionContactConstraints.size(); j += 2) {
    btMultiBodySolverConstraint& a = m_multiBodyFrictionContactConstraints[j];
    btMultiBodySolverConstraint& b = m_multiBodyFrictionContactConstraints[j + 1];
    if (a.m_frictionIndex != b.m_frictionIndex) continue;
    const btScalar total = m_multiBodyNormalContactConstraints[a.m_frictionIndex].m_appliedImpulse;
    for (btMultiBodySolverConstraint* c : {&a, &b}) {
      c->m_lowerLimit = -(c->m_friction * total);
      c->m_upperLimit = c->m_friction * total;
    }
    const btScalar r = resolveFrictionPair(a, b);
    residual = btMax(residual, r * r);
    for (btMultiBodySolverConstraint* c : {&b, &a}) {
      if (c->m_multiBodyA) c->m_multiBodyA->setPosUpdated(false);
      if (c->m_multiBodyB) c->m_multiBodyB->setPosUpdated(false);
    }
  }
  return residual;
}

btScalar JointRowSolver::solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                              btPersistentManifold** manifolds, int num_manifolds,
                                              btTypedConstraint** constraints, int num_constraints,
                                              const btContactSolverInfo& info, btIDebugDraw* debug_drawer) {
  const bool cone_friction = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) &&
                             !(info.m_solverMode & SOLVER_DISABLE_IMPLICIT_CONE_FRICTION);
  const bool own_contacts = cone_friction && m_multiBodySpinningFrictionContactConstraints.size() == 0 &&
                            m_multiBodyTorsionalFrictionContactConstraints.size() == 0;
  const btScalar non_contact_residual = solveNonContactRows(iteration, info);
  // Bullet's iteration for the rest (the rigid-body rows: this world has none; the contact rows unless they are
  // ours): the rows above hidden by their count (the array keeps its contents).
  const int n = m_multiBodyNonContactConstraints.size();
  m_multiBodyNonContactConstraints.resizeNoInitialize(0);
  const btScalar r =
      own_contacts
          ? btSequentialImpulseConstraintSolver::solveSingleIteration(iteration, bodies, num_bodies, manifolds,
                                                                      num_manifolds, constraints, num_constraints, info,
                                                                      debug_drawer)
          : btMultiBodyConstraintSolver::solveSingleIteration(iteration, bodies, num_bodies, manifolds, num_manifolds,
                                                              constraints, num_constraints, info, debug_drawer);
  m_multiBodyNonContactConstraints.resizeNoInitialize(n);
  const btScalar contact_residual = own_contacts ? solveContactRows(iteration, info) : btScalar(0);
  return btMax(btMax(r, non_contact_residual), contact_residual);
}

}  // namespace sim
}  // namespace replan
