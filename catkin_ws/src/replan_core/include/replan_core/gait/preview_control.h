/// @file
/// Kajita's preview control of the cart-table model (Kajita et al., ICRA 2003; "Introduction to Humanoid
/// Robotics", §4.4): the CoM jerk u minimises Σ Qe (p − p_ref)² + R u² for the cart-table ZMP p = x − (zc/g) ẍ,
/// with the ZMP reference known N samples ahead. The state feedback K and the preview gains f(1..N) follow from
/// the discrete algebraic Riccati equation, solved once at start-up.
///
/// Two deliberate choices: (1) the plain LQ tracking form rather than the integral servo of the 2003 paper;
/// when the reference starts moving right away (a 0.6 s initial double support) the integral form answers with
/// a ZMP transient of the order of a metre, the plain form with a few centimetres, and for a known model the
/// integral adds nothing. (2) The reference is assumed to stay at p_ref(k+N) beyond the window, and the exact
/// sum of the remaining gains is added to f(N); without it a constant reference is tracked with a 0.5 % bias
/// at N = 320, because the gains of the slow closed-loop mode decay over more than 1.6 s.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace replan {

/// One horizontal axis of the cart-table: CoM position, velocity, acceleration.
using CartState = Eigen::Vector3d;

class PreviewController {
 public:
  struct Design {
    double dt = 0.005;             ///< s
    double com_height = 0.8;       ///< m, height of the cart above the floor
    double gravity = 9.81;         ///< m/s²
    int horizon = 320;             ///< N, preview samples
    double tracking_weight = 1.0;  ///< Qe, weight of the ZMP error
    double jerk_weight = 1e-6;     ///< R, weight of the CoM jerk (Kajita's choice for 5 ms)
  };

  /// Solves the Riccati equation and computes the gains. Returns false with a reason on bad input or when the
  /// iteration does not converge.
  bool design(const Design& d, std::string* error);

  const Design& parameters() const { return design_; }
  int horizon() const { return design_.horizon; }
  int riccatiIterations() const { return iterations_; }
  /// The Riccati solution P (3×3) and its residual ‖P − DARE(P)‖ / ‖P‖.
  const Eigen::Matrix3d& riccati() const { return p_; }
  double riccatiResidual() const { return residual_; }
  const Eigen::RowVector3d& gainState() const { return k_; }
  /// f(j) for j = 1..N at index j − 1; the last one includes the tail beyond the window.
  const std::vector<double>& gainPreview() const { return f_; }

  /// ZMP of the cart-table for state x: x − (zc / g) ẍ. Real-time safe.
  double zmp(const CartState& x) const { return x[0] - zc_over_g_ * x[2]; }
  /// The jerk for state x(k) and the reference future_ref[0 .. N−1] = p_ref(k+1 .. k+N). Real-time safe.
  double jerk(const CartState& x, const double* future_ref) const;
  /// x(k+1) = A x(k) + B u. Real-time safe.
  CartState advance(const CartState& x, double jerk) const { return a_ * x + b_ * jerk; }

 private:
  Design design_;
  double zc_over_g_ = 0.0;
  Eigen::Matrix3d a_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d b_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d p_ = Eigen::Matrix3d::Zero();
  double residual_ = 0.0;
  Eigen::RowVector3d k_ = Eigen::RowVector3d::Zero();
  std::vector<double> f_;
  int iterations_ = 0;
};

}  // namespace replan
