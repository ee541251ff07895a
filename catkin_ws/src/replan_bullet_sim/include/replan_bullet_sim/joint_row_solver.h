/// @file
/// Bullet's multibody constraint solver, with the rows that act on one joint (the servos, the joint limits) resolved
/// by one multiply instead of a dot product over every degree of freedom of the multibody, and every multibody row's
/// two velocity updates (the solver's and the multibody's) in one loop. The contact rows (normal rows, then the
/// friction pairs on the implicit friction cone) are Bullet's arithmetic in Bullet's order. The result is the same to
/// the last bit: the skipped terms are exact zeros.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

namespace replan {
namespace sim {

class JointRowSolver : public btMultiBodyConstraintSolver {
 protected:
  btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int num_bodies, btPersistentManifold** manifolds,
                                        int num_manifolds, btTypedConstraint** constraints, int num_constraints,
                                        const btContactSolverInfo& info, btIDebugDraw* debug_drawer) override;
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                btPersistentManifold** manifolds, int num_manifolds, btTypedConstraint** constraints,
                                int num_constraints, const btContactSolverInfo& info,
                                btIDebugDraw* debug_drawer) override;

 private:
  /// Index of the one non-zero entry of the row's Jacobian on body A when nothing else of the row is non-zero, -1
  /// otherwise.
  int jointIndex(const btMultiBodySolverConstraint& row) const;
  btScalar solveNonContactRows(int iteration, const btContactSolverInfo& info);
  /// Implicit cone friction only, without spinning or torsional friction rows.
  btScalar solveContactRows(int iteration, const btContactSolverInfo& info);
  btScalar resolveJointRow(const btMultiBodySolverConstraint& row, int k);
  btScalar resolveRow(const btMultiBodySolverConstraint& row);
  btScalar resolveFrictionPair(const btMultiBodySolverConstraint& a, const btMultiBodySolverConstraint& b);
  btScalar unclampedDelta(const btMultiBodySolverConstraint& row);
  static btScalar clampImpulse(const btMultiBodySolverConstraint& row, btScalar delta);
  static btScalar clampCone(const btMultiBodySolverConstraint& row, btScalar sum, btScalar clip, btScalar delta);
  btScalar sideDot(const btMultiBody* body, int jac_index, int delta_index, int solver_body, const btVector3& normal,
                   const btVector3& relpos_cross_normal);
  void applyImpulse(const btMultiBodySolverConstraint& row, btScalar impulse);
  void applySide(btMultiBody* body, int jac_index, int delta_index, int solver_body, const btVector3& normal,
                 const btVector3& angular, btScalar impulse);
  void addResponse(btMultiBody* body, int jac_index, int delta_index, btScalar impulse);

  btAlignedObjectArray<int> joint_index_;  ///< by non-contact row; keeps its capacity from step to step
};

}  // namespace sim
}  // namespace replan
