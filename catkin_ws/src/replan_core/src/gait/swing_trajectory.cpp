#include "replan_core/gait/swing_trajectory.h"

#include <algorithm>

#include "replan_core/gait/interpolation.h"

namespace replan {

SwingTrajectory::SwingTrajectory(const Pose2D& start, const Pose2D& end, double apex_height, double duration,
                                 SwingShape shape)
    : start_(start),
      end_(end),
      delta_yaw_(wrapAngle(end.yaw - start.yaw)),
      apex_(std::max(0.0, apex_height)),
      clearance_(std::min(kClearance, 0.5 * std::max(0.0, apex_height))),
      duration_(duration > 0.0 ? duration : 1.0),
      shape_(shape) {
  if (shape_ == SwingShape::kLiftTraverseLower) clearance_ = apex_;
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
  return p.toIsometry(height(t, nullptr));
}

Eigen::Vector3d SwingTrajectory::velocity(double t, double* yaw_rate) const {
  t = std::clamp(t, 0.0, duration_);
  double ds = 0.0, dz = 0.0;
  horizontalPhase(t, &ds);
  height(t, &dz);
  if (yaw_rate) *yaw_rate = ds * delta_yaw_;
  return {ds * (end_.x - start_.x), ds * (end_.y - start_.y), dz};
}

}  // namespace replan
