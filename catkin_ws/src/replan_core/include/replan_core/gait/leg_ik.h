/// @file
/// Inverse kinematics of one 6-DoF leg: sole pose in the base frame → the six joint angles.
///
/// The generic solver is a damped Newton (Levenberg-Marquardt) iteration on the chain's geometric Jacobian,
/// warm-started from the previous sample, and works for any axis order the URDF gives. When the chain has the
/// HRP-2 geometry (hip yaw-roll-pitch with intersecting axes, knee and ankle pitch, ankle roll, the links along
/// the leg's z axis), a closed-form solver (Kajita et al., "Introduction to Humanoid Robotics", §2.5) is used
/// first; its result is verified by forward kinematics and handed to the Newton solver if it is not exact.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "replan_core/model/leg_chain.h"

namespace replan {

class LegIk {
 public:
  struct Options {
    double tolerance = 1e-10;  ///< stop iterating below this residual (m / rad)
    double accept = 1e-6;      ///< a solution with a larger residual is a failure
    int max_iterations = 60;
    double damping = 1e-3;  ///< Levenberg-Marquardt λ (m); raised on a step that does not reduce the error
    double max_step = 0.4;  ///< rad per iteration, keeps a far warm start from jumping branches
  };

  /// Binds to `chain` (which must outlive this object) and detects whether the closed form applies.
  bool build(const LegChain& chain, std::string* error);

  const LegChain& chain() const { return *chain_; }
  bool hasAnalyticSolver() const { return analytic_; }
  /// Tests force the generic path on robots that have the closed form.
  void setAnalyticEnabled(bool enabled) { use_analytic_ = enabled && analytic_; }
  bool analyticEnabled() const { return use_analytic_; }
  Options& options() { return options_; }
  const Options& options() const { return options_; }

  /// Solves for `target` (sole in the base frame). *q holds the warm start on entry and the solution on exit.
  /// Returns true when the residual (the larger of the position error in m and the orientation error in rad)
  /// is at most options().accept. Joint limits are not imposed; check them with LegChain::withinLimits().
  /// Real-time safe (no allocation).
  bool solve(const Eigen::Isometry3d& target, Vector6d* q, double* residual) const;
  /// solve(), also returning the pose of every chain link at the solution (LegChain::linkPoses), for the mass
  /// distribution. The closed form then costs one forward-kinematics pass, which also gives the residual.
  /// Real-time safe.
  bool solve(const Eigen::Isometry3d& target, Vector6d* q, double* residual,
             Eigen::Isometry3d link_poses[LegChain::kNumJoints]) const;
  /// The generic damped-Newton solver alone. Real-time safe.
  bool solveNumeric(const Eigen::Isometry3d& target, Vector6d* q, double* residual) const;
  /// The closed form alone; false when not applicable or the target is out of reach. Real-time safe.
  bool solveAnalytic(const Eigen::Isometry3d& target, Vector6d* q) const;
  /// Tries several starts (the given one, mid-range, zero, pseudo-random within limits) and prefers a solution
  /// within the joint limits. For a first posture without a good warm start; not real-time.
  bool solveGlobal(const Eigen::Isometry3d& target, Vector6d* q, double* residual) const;

  /// Residual of q for target: max(position error, orientation error). Real-time safe.
  double residual(const Vector6d& q, const Eigen::Isometry3d& target) const;

 private:
  const LegChain* chain_ = nullptr;
  Options options_;
  bool analytic_ = false;
  bool use_analytic_ = false;
  // Closed-form geometry: hip centre in the base frame, thigh, shank and ankle-to-sole lengths.
  Eigen::Vector3d hip_ = Eigen::Vector3d::Zero();
  double thigh_ = 0.0, shank_ = 0.0, foot_ = 0.0;
};

}  // namespace replan
