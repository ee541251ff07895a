/// @file
/// Bullet's multibody constraint solver, with the rows that act on one joint (the servos, the joint limits) resolved
/// by one multiply instead of a dot product over every degree of freedom of the multibody. The result is the same
/// to the last bit: the skipped terms are exact zeros. The contact rows are Bullet's.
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
  btScalar resolveJointRow(const btMultiBodySolverConstraint& row, int k);

  btAlignedObjectArray<int> joint_index_;  ///< by non-contact row; keeps its capacity from step to step
};

}  // namespace sim
}  // namespace replan
