#include "replan_core/gait/swing_trajectory.h"

#include <algorithm>
#include <cmath>

#include "replan_core/gait/interpolation.h"

namespace replan {

SwingTrajectory::SwingTrajectory(const Pose2D& start, const Pose2D& end, double apex_height, double duration,
                                 SwingShape shape, double toe_pitch, double toe_offset)
    : start_(start),
      end_(end),
      delta_yaw_(wrapAngle(end.yaw - start.yaw)),
      apex_(std::max(0.0, apex_height)),
      clearance_(std::min(kClearance, 0.5 * std::max(0.0, apex_height))),
      duration_(duration > 0.0 ? duration : 1.0),
      shape_(shape),
      toe_pitch_(shape == SwingShape::kLiftTraverseLower ? toe_pitch : 0.0),
      toe_offset_(toe_offset) {
  if (shape_ == SwingShape::kLiftTraverseLower) clearance_ = apex_;
}

double SwingTrajectory::pitch(double t, double* rate) const {
  if (rate) *rate = 0.0;
  if (toe_pitch_ == 0.0) return 0.0;
  t = std::clamp(t, 0.0, duration_);
  const double t_rise = kRiseFraction * duration_, t_flat = (1.0 - kTraverseFraction) * duration_;
  if (t <= t_rise) {
    if (rate) *rate = toe_pitch_ * quinticStepRate(t / t_rise) / t_rise;
    return toe_pitch_ * quinticStep(t / t_rise);
  }
  const double u = std::min(1.0, (t - t_rise) / (t_flat - t_rise));
  if (rate) *rate = -toe_pitch_ * quinticStepRate(u) / (t_flat - t_rise);
  return toe_pitch_ * (1.0 - quinticStep(u));
}

double SwingTrajectory::horizontalPhase(double t, double* rate) const {
  const double f = shape_ == SwingShape::kLiftTraverseLower ? kTraverseFraction : kLiftFraction;
  const double t0 = f * duration_, t1 = (1.0 - f) * duration_;
  const double tau = (t - t0) / (t1 - t0);
  if (rate) *rate = quinticStepRate(tau) / (t1 - t0);
  return quinticStep(tau);
}

double SwingTrajectory::height(double t, double* rate) const {
  // Lift: up over [0, t_lift], held, down over [T − t_lift, T]. The obstacle shape lifts to the apex itself.
  if (shape_ == SwingShape::kLiftTraverseLower) {
    const double t_rise = kRiseFraction * duration_;
    const double u = t < 0.5 * duration_ ? t / t_rise : (duration_ - t) / t_rise;
    const double sign = t < 0.5 * duration_ ? 1.0 : -1.0;
    if (rate) *rate = sign * apex_ * quinticStepRate(u) / t_rise;
    return apex_ * quinticStep(u);
  }
  const double t_lift = 2.0 * kLiftFraction * duration_;
  double lift = clearance_, lift_rate = 0.0;
  if (t < t_lift) {
    lift = clearance_ * quinticStep(t / t_lift);
    lift_rate = clearance_ * quinticStepRate(t / t_lift) / t_lift;
  } else if (t > duration_ - t_lift) {
    lift = clearance_ * quinticStep((duration_ - t) / t_lift);
    lift_rate = -clearance_ * quinticStepRate((duration_ - t) / t_lift) / t_lift;
  }
  // Bump over the phase: zero slope at s = 0 and 1, where s' = s'' = 0 too, so it joins in position, velocity
  // and acceleration.
  double ds = 0.0;
  const double s = horizontalPhase(t, &ds);
  const double rise = apex_ - clearance_;
  if (rate) *rate = lift_rate + rise * 32.0 * s * (1.0 - s) * (1.0 - 2.0 * s) * ds;
  return lift + rise * 16.0 * s * s * (1.0 - s) * (1.0 - s);
}

Eigen::Isometry3d SwingTrajectory::pose(double t) const {
  t = std::clamp(t, 0.0, duration_);
  const double s = horizontalPhase(t, nullptr);
  const Pose2D p(start_.x + s * (end_.x - start_.x), start_.y + s * (end_.y - start_.y),
                 wrapAngle(start_.yaw + s * delta_yaw_));
  Eigen::Isometry3d pose = p.toIsometry(height(t, nullptr));
  const double phi = pitch(t);
  if (phi != 0.0) {
    // About the toe edge: the centre moves by (l (1 − cos φ), 0, l sin φ) in the sole's yaw frame.
    pose.translation() +=
        pose.linear() * Eigen::Vector3d(toe_offset_ * (1.0 - std::cos(phi)), 0.0, toe_offset_ * std::sin(phi));
    pose.linear() = pose.linear() * Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitY()).toRotationMatrix();
  }
  return pose;
}

Eigen::Vector3d SwingTrajectory::velocity(double t, double* yaw_rate) const {
  t = std::clamp(t, 0.0, duration_);
  double ds = 0.0, dz = 0.0;
  horizontalPhase(t, &ds);
  height(t, &dz);
  if (yaw_rate) *yaw_rate = ds * delta_yaw_;
  Eigen::Vector3d v(ds * (end_.x - start_.x), ds * (end_.y - start_.y), dz);
  double dphi = 0.0;
  const double phi = pitch(t, &dphi);
  if (phi != 0.0 || dphi != 0.0) {
    // The toe-pivot offset of pose(): its rate from the pitch, and from the yaw turning it.
    const double yaw = start_.yaw + horizontalPhase(t, nullptr) * delta_yaw_;
    const Eigen::Matrix3d rz = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d off(toe_offset_ * (1.0 - std::cos(phi)), 0.0, toe_offset_ * std::sin(phi));
    v += rz * Eigen::Vector3d(toe_offset_ * std::sin(phi) * dphi, 0.0, toe_offset_ * std::cos(phi) * dphi);
    v += Eigen::Vector3d::UnitZ().cross(rz * off) * (ds * delta_yaw_);
  }
  return v;
}

}  // namespace replan
