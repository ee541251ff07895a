#include "replan_core/gait/leg_ik.h"

#include <algorithm>
#include <cmath>

namespace replan {
namespace {

constexpr double kGeometryTolerance = 1e-9;

bool isIdentityRotation(const Eigen::Isometry3d& t) {
  return (t.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < kGeometryTolerance;
}

bool isZero(const Eigen::Vector3d& v) { return v.cwiseAbs().maxCoeff() < kGeometryTolerance; }

// A translation purely along -z by a non-negative length; returns the length or -1.
double downLength(const Eigen::Isometry3d& t) {
  const Eigen::Vector3d p = t.translation();
  if (std::abs(p.x()) > kGeometryTolerance || std::abs(p.y()) > kGeometryTolerance || p.z() > kGeometryTolerance)
    return -1.0;
  return -p.z();
}

Eigen::Matrix<double, 6, 1> poseError(const Eigen::Isometry3d& target, const Eigen::Isometry3d& current) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - current.translation();
  const Eigen::AngleAxisd aa(target.linear() * current.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

double norm(const Eigen::Matrix<double, 6, 1>& e) { return std::max(e.head<3>().norm(), e.tail<3>().norm()); }

}  // namespace

bool LegIk::build(const LegChain& chain, std::string* error) {
  chain_ = &chain;
  analytic_ = use_analytic_ = false;
  if (chain.jointNames().size() != LegChain::kNumJoints) {
    if (error) *error = "leg IK: the leg chain is not built";
    return false;
  }
  Eigen::Isometry3d pre[LegChain::kNumJoints];
  Eigen::Vector3d axes[LegChain::kNumJoints];
  bool revolute = true;
  for (int i = 0; i < LegChain::kNumJoints; ++i) {
    pre[i] = chain.preTransform(i);
    axes[i] = chain.axis(i);
    revolute = revolute && !chain.prismatic(i);
  }
  const Eigen::Isometry3d& tip = chain.tipTransform();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d expected[LegChain::kNumJoints] = {z, x, y, y, y, x};
  bool ok = revolute && isIdentityRotation(tip);
  for (int i = 0; ok && i < LegChain::kNumJoints; ++i) ok = isIdentityRotation(pre[i]) && isZero(axes[i] - expected[i]);
  ok = ok && isZero(pre[1].translation()) && isZero(pre[2].translation()) && isZero(pre[5].translation());
  const double a = downLength(pre[3]), b = downLength(pre[4]), c = downLength(tip);
  ok = ok && a > 1e-3 && b > 1e-3 && c >= 0.0;
  if (ok) {
    analytic_ = use_analytic_ = true;
    hip_ = pre[0].translation();
    thigh_ = a;
    shank_ = b;
    foot_ = c;
  }
  return true;
}

double LegIk::residual(const Vector6d& q, const Eigen::Isometry3d& target) const {
  return norm(poseError(target, chain_->forward(q)));
}

bool LegIk::solveAnalytic(const Eigen::Isometry3d& target, Vector6d* q) const {
  if (!analytic_) return false;
  const Eigen::Matrix3d& rf = target.linear();
  const Eigen::Vector3d ankle = target.translation() + rf * Eigen::Vector3d(0.0, 0.0, foot_);
  const Eigen::Vector3d r = rf.transpose() * (hip_ - ankle);  // ankle → hip, in the foot frame
  const double c = r.norm();
  const double a = thigh_, b = shank_;
  const double cos_knee = (c * c - a * a - b * b) / (2.0 * a * b);
  if (!(cos_knee < 1.0) || !(cos_knee > -1.0) || c < 1e-9) return false;  // straight or folded: out of reach
  const double knee = std::acos(cos_knee);
  const double ankle_sub = std::asin(std::clamp(a / c * std::sin(M_PI - knee), -1.0, 1.0));
  double ankle_roll = std::atan2(r.y(), r.z());
  if (ankle_roll > M_PI / 2) ankle_roll -= M_PI;
  if (ankle_roll < -M_PI / 2) ankle_roll += M_PI;
  const double sign_z = r.z() >= 0.0 ? 1.0 : -1.0;
  const double ankle_pitch = -std::atan2(r.x(), sign_z * std::sqrt(r.y() * r.y() + r.z() * r.z())) - ankle_sub;
  const Eigen::Matrix3d rh = rf * Eigen::AngleAxisd(-ankle_roll, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                             Eigen::AngleAxisd(-ankle_pitch - knee, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const double yaw = std::atan2(-rh(0, 1), rh(1, 1));
  const double roll = std::atan2(rh(2, 1), -rh(0, 1) * std::sin(yaw) + rh(1, 1) * std::cos(yaw));
  const double pitch = std::atan2(-rh(2, 0), rh(2, 2));
  *q << yaw, roll, pitch, knee, ankle_pitch, ankle_roll;
  return true;
}

bool LegIk::solveNumeric(const Eigen::Isometry3d& target, Vector6d* q, double* residual) const {
  Matrix6d jac;
  Vector6d x = *q;
  Eigen::Matrix<double, 6, 1> e = poseError(target, chain_->forward(x, &jac));
  double err = norm(e);
  double lambda = options_.damping;
  for (int it = 0; it < options_.max_iterations && err > options_.tolerance; ++it) {
    const Matrix6d jjt = jac * jac.transpose() + lambda * lambda * Matrix6d::Identity();
    Vector6d dq = jac.transpose() * jjt.llt().solve(e);
    const double biggest = dq.cwiseAbs().maxCoeff();
    if (biggest > options_.max_step) dq *= options_.max_step / biggest;
    const Vector6d candidate = x + dq;
    Matrix6d jac_candidate;
    const Eigen::Matrix<double, 6, 1> e_candidate = poseError(target, chain_->forward(candidate, &jac_candidate));
    const double err_candidate = norm(e_candidate);
    if (err_candidate < err) {
      x = candidate;
      e = e_candidate;
      err = err_candidate;
      jac = jac_candidate;
      lambda = std::max(options_.damping, 0.5 * lambda);
    } else {
      lambda *= 4.0;  // the linearisation overshot: damp more (Levenberg-Marquardt)
      if (lambda > 1e3) break;
    }
  }
  *q = x;
  if (residual) *residual = err;
  return err <= options_.accept;
}

bool LegIk::solve(const Eigen::Isometry3d& target, Vector6d* q, double* residual) const {
  if (use_analytic_) {
    Vector6d qa;
    if (solveAnalytic(target, &qa)) {
      const double r = this->residual(qa, target);
      if (r <= options_.tolerance * 100.0) {
        *q = qa;
        if (residual) *residual = r;
        return true;
      }
      *q = qa;  // a near miss is still the best warm start
    }
  }
  return solveNumeric(target, q, residual);
}

bool LegIk::solve(const Eigen::Isometry3d& target, Vector6d* q, double* residual,
                  Eigen::Isometry3d link_poses[LegChain::kNumJoints]) const {
  if (use_analytic_) {
    Vector6d qa;
    if (solveAnalytic(target, &qa)) {
      chain_->linkPoses(qa, link_poses);
      const double r = norm(poseError(target, link_poses[LegChain::kNumJoints - 1] * chain_->tipTransform()));
      *q = qa;
      if (r <= options_.tolerance * 100.0) {
        if (residual) *residual = r;
        return true;
      }
    }
  }
  const bool ok = solveNumeric(target, q, residual);
  chain_->linkPoses(*q, link_poses);
  return ok;
}

bool LegIk::solveGlobal(const Eigen::Isometry3d& target, Vector6d* q, double* residual) const {
  const LegChain& ch = *chain_;
  Vector6d best = *q;
  double best_res = 1e300;
  uint64_t seed = 0x9E3779B97F4A7C15ull;
  auto random01 = [&seed]() {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(seed >> 11) * (1.0 / 9007199254740992.0);
  };
  for (int attempt = 0; attempt < 40; ++attempt) {
    Vector6d start;
    if (attempt == 0) {
      start = *q;
    } else if (attempt == 1) {
      start = 0.5 * (ch.lower() + ch.upper());
    } else if (attempt == 2) {
      start.setZero();
    } else {
      for (int i = 0; i < LegChain::kNumJoints; ++i)
        start[i] = ch.lower()[i] + random01() * (ch.upper()[i] - ch.lower()[i]);
    }
    double res = 1e300;
    Vector6d x = start;
    const bool ok = solve(target, &x, &res);
    const bool in_limits = ok && ch.withinLimits(x, 1e-9);
    if (in_limits) {
      *q = x;
      if (residual) *residual = res;
      return true;
    }
    if (res < best_res) {  // none within the limits so far: keep the closest for the caller's diagnosis
      best = x;
      best_res = res;
    }
  }
  *q = best;
  if (residual) *residual = best_res;
  return best_res <= options_.accept;
}

}  // namespace replan
