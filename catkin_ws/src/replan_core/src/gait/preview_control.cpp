#include "replan_core/gait/preview_control.h"

#include <cmath>

namespace replan {

bool PreviewController::design(const Design& d, std::string* error) {
  if (!(d.dt > 0.0) || !(d.com_height > 0.0) || !(d.gravity > 0.0) || d.horizon < 1 || !(d.tracking_weight > 0.0) ||
      !(d.jerk_weight > 0.0)) {
    if (error) *error = "preview control: dt, com_height, gravity, horizon and weights must be positive";
    return false;
  }
  design_ = d;
  const double t = d.dt;
  zc_over_g_ = d.com_height / d.gravity;
  a_ << 1.0, t, t * t / 2.0, 0.0, 1.0, t, 0.0, 0.0, 1.0;
  b_ << t * t * t / 6.0, t * t / 2.0, t;
  const Eigen::RowVector3d c(1.0, 0.0, -zc_over_g_);
  const Eigen::Matrix3d q = c.transpose() * d.tracking_weight * c;
  const double r = d.jerk_weight;

  auto riccatiMap = [&](const Eigen::Matrix3d& p) -> Eigen::Matrix3d {
    const Eigen::Vector3d pb = p * b_;
    return q + a_.transpose() * (p - pb * pb.transpose() / (r + b_.dot(pb))) * a_;
  };
  // Fixed-point iteration of the DARE; relative tolerance, because P spans many orders of magnitude.
  Eigen::Matrix3d p = q;
  constexpr int kMaxIterations = 200000;
  int it = 0;
  for (; it < kMaxIterations; ++it) {
    const Eigen::Matrix3d next = riccatiMap(p);
    const double change = (next - p).norm();
    p = 0.5 * (next + next.transpose());
    if (change <= 1e-14 * p.norm()) break;
  }
  iterations_ = it;
  residual_ = (riccatiMap(p) - p).norm() / p.norm();
  if (it >= kMaxIterations || !p.allFinite() || !(residual_ < 1e-9)) {
    if (error) *error = "preview control: the Riccati iteration did not converge";
    return false;
  }
  p_ = p;
  const double s = r + b_.dot(p * b_);
  k_ = (b_.transpose() * p * a_) / s;
  const Eigen::Matrix3d act = (a_ - b_ * k_).transpose();
  Eigen::Vector3d x = c.transpose() * d.tracking_weight;
  f_.assign(d.horizon, 0.0);
  for (int j = 0; j < d.horizon; ++j) {
    f_[j] = b_.dot(x) / s;
    x = act * x;
  }
  // Σ_{j>N} f(j) = B' (Acᵀ)^N (I − Acᵀ)⁻¹ Cᵀ Qe / s, the closed loop being stable.
  f_.back() += b_.dot((Eigen::Matrix3d::Identity() - act).partialPivLu().solve(x)) / s;
  return true;
}

double PreviewController::jerk(const CartState& x, const double* future_ref) const {
  // Eigen's dot product vectorises (the plain loop does not, its summation order being fixed).
  const int n = design_.horizon;
  const double preview =
      Eigen::Map<const Eigen::VectorXd>(f_.data(), n).dot(Eigen::Map<const Eigen::VectorXd>(future_ref, n));
  return preview - k_.dot(x);
}

}  // namespace replan
