#include "replan_bullet_sim/joint_row_solver.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>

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

// btMultiBodyConstraintSolver::resolveSingleConstraintRowGeneric for a row whose Jacobian is zero but at k.
btScalar JointRowSolver::resolveJointRow(const btMultiBodySolverConstraint& c, int k) {
  btScalar delta_impulse = c.m_rhs - btScalar(c.m_appliedImpulse) * c.m_cfm;
  const btScalar dot = m_data.m_jacobians[c.m_jacAindex + k] * m_data.m_deltaVelocities[c.m_deltaVelAindex + k];
  delta_impulse -= dot * c.m_jacDiagABInv;
  const btScalar sum = btScalar(c.m_appliedImpulse) + delta_impulse;
  if (sum < c.m_lowerLimit) {
    delta_impulse = c.m_lowerLimit - c.m_appliedImpulse;
    c.m_appliedImpulse = c.m_lowerLimit;
  } else if (sum > c.m_upperLimit) {
    delta_impulse = c.m_upperLimit - c.m_appliedImpulse;
    c.m_appliedImpulse = c.m_upperLimit;
  } else {
    c.m_appliedImpulse = sum;
  }
  // applyDeltaVee and btMultiBody::applyDeltaVeeMultiDof2 in one loop: the solver's delta velocities and the
  // multibody's own accumulator (only readable through a const accessor; the multibody is not const).
  const btScalar* __restrict__ response = &m_data.m_deltaVelocitiesUnitImpulse[c.m_jacAindex];
  btScalar* __restrict__ solver_delta = &m_data.m_deltaVelocities[c.m_deltaVelAindex];
  btScalar* __restrict__ body_delta = const_cast<btScalar*>(c.m_multiBodyA->getDeltaVelocityVector());
  const int ndof = c.m_multiBodyA->getNumDofs() + 6;
  for (int i = 0; i < ndof; ++i) {
    const btScalar dv = response[i] * delta_impulse;
    solver_delta[i] += dv;
    body_delta[i] += dv;
  }
  return delta_impulse / c.m_jacDiagABInv;
}

btScalar JointRowSolver::solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                              btPersistentManifold** manifolds, int num_manifolds,
                                              btTypedConstraint** constraints, int num_constraints,
                                              const btContactSolverInfo& info, btIDebugDraw* debug_drawer) {
  // The non-contact rows as Bullet orders them (it solves the rigid-body rows before them; this world has none).
  const int n = m_multiBodyNonContactConstraints.size();
  btScalar non_contact_residual = 0;
  for (int inner = 0; inner < info.m_numNonContactInnerIterations; ++inner) {
    non_contact_residual = 0;
    for (int j = 0; j < n; ++j) {
      const int index = iteration & 1 ? j : n - 1 - j;
      btMultiBodySolverConstraint& row = m_multiBodyNonContactConstraints[index];
      const int k = joint_index_[index];
      const btScalar residual = k >= 0 ? resolveJointRow(row, k) : resolveSingleConstraintRowGeneric(row);
      non_contact_residual = btMax(non_contact_residual, residual * residual);
      if (row.m_multiBodyA) row.m_multiBodyA->setPosUpdated(false);
      if (row.m_multiBodyB) row.m_multiBodyB->setPosUpdated(false);
    }
  }
  // Bullet's iteration for the rest: the rows above hidden by their count (the array keeps its contents).
  m_multiBodyNonContactConstraints.resizeNoInitialize(0);
  const btScalar r = btMultiBodyConstraintSolver::solveSingleIteration(
      iteration, bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info, debug_drawer);
  m_multiBodyNonContactConstraints.resizeNoInitialize(n);
  return btMax(r, non_contact_residual);
}

}  // namespace sim
}  // namespace replan
