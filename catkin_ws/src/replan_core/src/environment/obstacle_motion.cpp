#include "replan_core/environment/obstacle_motion.h"

#include <algorithm>
#include <cmath>

namespace replan {

namespace {

/// Prior standard deviations of the velocities of an obstacle seen once: anything a walking-scale obstacle does.
constexpr double kPriorSpeed = 3.0;         // m/s
constexpr double kPriorAngularSpeed = 4.0;  // rad/s
// s between the past poses kept for an oscillating obstacle's envelope: 80 over the default 4 s memory.
constexpr double kEnvelopeStep = 0.05;

/// exp of a rotation vector (rad) as a quaternion.
Eigen::Quaterniond rotationOf(const Eigen::Vector3d& v) {
  const double a = v.norm();
  if (a < 1e-12) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, v / a));
}

/// log of a rotation as a rotation vector (rad), the shorter way round.
Eigen::Vector3d rotationVector(Eigen::Quaterniond q) {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::AngleAxisd aa(q.normalized());
  return aa.angle() * aa.axis();
}

/// A least-squares line x(t) = value + slope (t - t_end) through the window, per axis, with the standard deviations
/// of both for measurement noise `sigma` (or the residuals' spread, when larger).
struct LineFit {
  Eigen::Vector3d value = Eigen::Vector3d::Zero(), slope = Eigen::Vector3d::Zero();
  double value_sigma = 0.0, slope_sigma = 0.0;
  /// The standard deviation of the line's value `dt` after t_end.
  double sigmaAt(double dt) const { return std::hypot(value_sigma, slope_sigma * dt); }
};

template <typename Window, typename Get>
LineFit fitLine(const Window& w, Get get, double sigma, double prior_slope) {
  LineFit f;
  const double n = static_cast<double>(w.size());
  const double t_end = w.back().t;
  double tm = 0.0;
  Eigen::Vector3d xm = Eigen::Vector3d::Zero();
  for (const auto& s : w) {
    tm += (s.t - t_end) / n;
    xm += get(s) / n;
  }
  double stt = 0.0;
  Eigen::Vector3d stx = Eigen::Vector3d::Zero();
  for (const auto& s : w) {
    const double dt = s.t - t_end - tm;
    stt += dt * dt;
    stx += dt * (get(s) - xm);
  }
  if (w.size() < 2 || stt <= 0.0) {
    f.value = get(w.back());
    f.value_sigma = sigma;
    f.slope_sigma = prior_slope;
    return f;
  }
  f.slope = stx / stt;
  f.value = xm - f.slope * tm;
  if (w.size() > 2) {  // the residuals' spread, when the noise is larger than configured
    double ss = 0.0;
    for (const auto& s : w) ss += (get(s) - (f.value + f.slope * (s.t - t_end))).squaredNorm();
    sigma = std::max(sigma, std::sqrt(ss / (3.0 * (n - 2.0))));
  }
  f.slope_sigma = sigma / std::sqrt(stt);
  f.value_sigma = sigma * std::sqrt(1.0 / n + tm * tm / stt);
  return f;
}

}  // namespace

const char* toString(MotionUpdate u) {
  switch (u) {
    case MotionUpdate::kStarted:
      return "started";
    case MotionUpdate::kUpdated:
      return "updated";
    case MotionUpdate::kOutlier:
      return "outlier";
    case MotionUpdate::kJumped:
      return "jumped";
    case MotionUpdate::kNotMonotonic:
      return "not later than the last measurement";
    case MotionUpdate::kInvalidPose:
      return "invalid pose";
  }
  return "?";
}

const ParameterTable<ObstacleMotionParameters>& ObstacleMotionParameters::parameterTable() {
  using P = ObstacleMotionParameters;
  using R = ParameterRange;
  static const ParameterTable<P> table = {
      {"window", &P::window, R::openClosed(0.0, 10.0), "s", "measurements the velocity is fitted over"},
      {"position_noise", &P::position_noise, R::openClosed(0.0, 1.0), "m",
       "standard deviation of a measured position per axis (at least)"},
      {"orientation_noise", &P::orientation_noise, R::openClosed(0.0, 1.0), "rad",
       "standard deviation of a measured rotation per axis (at least)"},
      {"gate", &P::gate, R::closed(1.0, 100.0), "sigma",
       "a measurement beyond this many standard deviations from the prediction is an outlier"},
      {"jump_after", &P::jump_after, R::closed(1, 1000), "", "outliers in a row after which the obstacle has jumped"},
      {"prediction_acceleration", &P::prediction_acceleration, R::closed(0.0, 20.0), "m/s^2",
       "acceleration a prediction allows beyond the estimate's uncertainty (braking, turning)"},
      {"prediction_angular_acceleration", &P::prediction_angular_acceleration, R::closed(0.0, 50.0), "rad/s^2",
       "the same for the rotation"},
      {"still_speed", &P::still_speed, R::closed(0.0, 10.0), "m/s", "a speed below this counts as still"},
      {"still_angular_speed", &P::still_angular_speed, R::closed(0.0, 10.0), "rad/s",
       "an angular speed below this counts as still"},
      {"min_moving_samples", &P::min_moving_samples, R::closed(2, 10000), "",
       "measurements in the window before an obstacle can count as moving"},
      {"still_sigmas", &P::still_sigmas, R::closed(0.0, 100.0), "sigma",
       "a speed within this many standard deviations of its estimate counts as still"},
      {"stale_after", &P::stale_after, R::openClosed(0.0, 60.0), "s",
       "without a measurement for this long the motion is no longer believed"},
      {"envelope_memory", &P::envelope_memory, R::closed(0.0, 60.0), "s",
       "an obstacle whose velocity reversed within this long is checked anywhere in its range over it (0: never)"},
  };
  return table;
}

bool ObstacleMotionParameters::validate(std::string* error) const {
  return validateTable(parameterTable(), *this, "obstacle motion", error);
}

ObstaclePose ObstacleMotion::predict(double t) const {
  ObstaclePose p;
  p.position = oscillating ? envelope_center : Eigen::Vector3d(position + t * velocity);
  p.orientation = (rotationOf(t * angular_velocity) * orientation).normalized();
  return p;
}

double ObstacleMotion::positionSigma(double t) const { return std::hypot(position_sigma, velocity_sigma * t); }

double ObstacleMotion::rotationSigma(double t) const {
  return turning ? std::hypot(rotation_sigma, angular_velocity_sigma * t) : rotation_sigma;
}

ObstacleMotionEstimator::ObstacleMotionEstimator(const ObstacleMotionParameters& params) : params_(params) {}

void ObstacleMotionEstimator::start(Track* t, double stamp, const ObstaclePose& pose, bool keep_past) const {
  if (!keep_past) {
    t->past.clear();
    t->last_moving_velocity.setZero();
    t->last_reversal = -1e300;
  }
  t->window.clear();
  t->reference = pose.orientation.normalized();
  t->outliers_in_row = 0;
  t->m = ObstacleMotion();
  t->m.prediction_acceleration = params_.prediction_acceleration;
  t->m.prediction_angular_acceleration = params_.prediction_angular_acceleration;
  fuse(t, stamp, pose);
}

bool ObstacleMotionEstimator::withinGate(const Track& t, double stamp, const ObstaclePose& pose) const {
  const ObstacleMotion& m = t.m;
  const double dt = stamp - m.stamp;
  // The fitted velocities, not the reported ones (zero while still): a slow obstacle must not drift out of its gate.
  ObstaclePose p;
  p.position = m.position + dt * t.velocity;
  p.orientation = rotationOf(dt * t.angular_velocity) * m.orientation;
  const double sp = std::hypot(std::hypot(m.position_sigma, m.velocity_sigma * dt), params_.position_noise);
  const double sr = std::hypot(std::hypot(m.rotation_sigma, m.angular_velocity_sigma * dt), params_.orientation_noise);
  const double dp = (pose.position - p.position).cwiseAbs().maxCoeff();
  const double dr = rotationVector(pose.orientation.normalized() * p.orientation.conjugate()).cwiseAbs().maxCoeff();
  return dp <= params_.gate * sp && dr <= params_.gate * sr;
}

void ObstacleMotionEstimator::fuse(Track* t, double stamp, const ObstaclePose& pose) const {
  t->window.push_back({stamp, pose.position, rotationVector(pose.orientation.normalized() * t->reference.conjugate())});
  while (t->window.size() > 2 && stamp - t->window.front().t > params_.window) t->window.pop_front();
  const LineFit pos = fitLine(
      t->window, [](const Sample& s) { return s.position; }, params_.position_noise, kPriorSpeed);
  const LineFit rot = fitLine(
      t->window, [](const Sample& s) { return s.rotation; }, params_.orientation_noise, kPriorAngularSpeed);
  ObstacleMotion& m = t->m;
  m.stamp = stamp;
  m.samples = static_cast<int>(t->window.size());
  m.position = pos.value;
  m.orientation = (rotationOf(rot.value) * t->reference).normalized();
  m.position_sigma = pos.value_sigma;
  m.velocity_sigma = pos.slope_sigma;
  m.rotation_sigma = rot.value_sigma;
  m.angular_velocity_sigma = rot.slope_sigma;
  // The rotation vectors are taken from the reference: their slope is the angular velocity while the window's
  // rotation stays small; move the reference along so that it does.
  if (rot.value.norm() > 0.5) {
    const Eigen::Quaterniond old = t->reference;
    t->reference = m.orientation;
    for (Sample& s : t->window) s.rotation = rotationVector(rotationOf(s.rotation) * old * t->reference.conjugate());
  }
  t->velocity = pos.slope;
  t->angular_velocity = rot.slope;
  classify(&m, pos.slope, rot.slope);
  updateEnvelope(t);
}

namespace {

void clearEnvelope(ObstacleMotion* m) {
  m->oscillating = false;
  m->envelope_center.setZero();
  m->envelope_half.setZero();
  m->envelope_rotation = 0.0;
}

}  // namespace

void ObstacleMotionEstimator::updateEnvelope(Track* t) const {
  ObstacleMotion& m = t->m;
  clearEnvelope(&m);
  if (params_.envelope_memory <= 0.0) return;
  if (t->past.empty() || m.stamp - t->past.back().t >= kEnvelopeStep)
    t->past.push_back({m.stamp, m.position, m.orientation});
  while (t->past.size() > 1 && m.stamp - t->past.front().t > params_.envelope_memory) t->past.pop_front();
  if (!m.still) {  // beyond its noise: a velocity against the last one found moving is a reversal
    if (m.velocity.dot(t->last_moving_velocity) < 0.0) t->last_reversal = m.stamp;
    t->last_moving_velocity = m.velocity;
  }
  if (m.stamp - t->last_reversal > params_.envelope_memory) return;
  Eigen::Vector3d lo = m.position, hi = m.position;
  for (const PastPose& p : t->past) {
    lo = lo.cwiseMin(p.position);
    hi = hi.cwiseMax(p.position);
    m.envelope_rotation = std::max(m.envelope_rotation, m.orientation.angularDistance(p.orientation));
  }
  m.oscillating = true;
  m.still = false;
  m.turning = false;  // the envelope's rotation holds its turns
  m.velocity.setZero();
  m.angular_velocity.setZero();
  m.envelope_center = 0.5 * (lo + hi);
  m.envelope_half = 0.5 * (hi - lo);
}

void ObstacleMotionEstimator::classify(ObstacleMotion* m, const Eigen::Vector3d& velocity,
                                       const Eigen::Vector3d& angular_velocity) const {
  // Within the noise: every axis within still_sigmas of zero (the sigmas are per axis).
  const bool still_v = velocity.norm() < params_.still_speed ||
                       velocity.cwiseAbs().maxCoeff() < params_.still_sigmas * m->velocity_sigma;
  const bool still_w = angular_velocity.norm() < params_.still_angular_speed ||
                       angular_velocity.cwiseAbs().maxCoeff() < params_.still_sigmas * m->angular_velocity_sigma;
  const bool settled = m->samples >= params_.min_moving_samples;
  m->still = (still_v && still_w) || !settled;
  m->turning = settled && !still_w;
  m->velocity = still_v || !settled ? Eigen::Vector3d::Zero() : velocity;
  m->angular_velocity = still_w || !settled ? Eigen::Vector3d::Zero() : angular_velocity;
}

MotionUpdate ObstacleMotionEstimator::update(const std::string& id, double stamp, const ObstaclePose& pose) {
  std::string error;
  if (!std::isfinite(stamp) || validatePose(pose, &error) != MapStatus::kOk) {
    ++refused_;
    return MotionUpdate::kInvalidPose;
  }
  auto it = tracks_.find(id);
  if (it == tracks_.end()) {
    start(&tracks_[id], stamp, pose, false);
    return MotionUpdate::kStarted;
  }
  Track& t = it->second;
  if (!(stamp > t.m.stamp)) {
    ++refused_;
    return MotionUpdate::kNotMonotonic;
  }
  if (stamp - t.m.stamp > params_.stale_after) {  // its motion since is unknown: no gate to hold it to
    // Frames dropped while the node was busy: an oscillating obstacle's recent range still bounds it.
    start(&t, stamp, pose, true);
    return MotionUpdate::kStarted;
  }
  if (withinGate(t, stamp, pose)) {
    t.outliers_in_row = 0;
    fuse(&t, stamp, pose);
    return MotionUpdate::kUpdated;
  }
  if (++t.outliers_in_row < params_.jump_after) {
    ++outliers_;
    return MotionUpdate::kOutlier;
  }
  ++jumps_;
  start(&t, stamp, pose, true);  // where it was still counts for an oscillating one (within envelope_memory)
  return MotionUpdate::kJumped;
}

MotionFrameResult ObstacleMotionEstimator::update(const ObstacleFrame& frame, double stamp) {
  MotionFrameResult r;
  for (const ObstacleEntry& e : frame) {
    switch (update(e.id, stamp, e.pose)) {
      case MotionUpdate::kStarted:
        ++r.started;
        break;
      case MotionUpdate::kUpdated:
        ++r.updated;
        break;
      case MotionUpdate::kOutlier:
        ++r.outliers;
        break;
      case MotionUpdate::kJumped:
        ++r.jumped;
        break;
      case MotionUpdate::kNotMonotonic:
      case MotionUpdate::kInvalidPose:
        ++r.refused;
        break;
    }
  }
  return r;
}

void ObstacleMotionEstimator::remove(const std::string& id) { tracks_.erase(id); }

void ObstacleMotionEstimator::clear() { tracks_.clear(); }

bool ObstacleMotionEstimator::at(const std::string& id, double now, ObstacleMotion* motion) const {
  const auto it = tracks_.find(id);
  if (it == tracks_.end()) return false;
  *motion = it->second.m;
  if (now - motion->stamp > params_.stale_after) {
    motion->stale = true;
    motion->still = true;
    motion->turning = false;
    clearEnvelope(motion);
    motion->velocity.setZero();
    motion->angular_velocity.setZero();
  }
  return true;
}

std::vector<std::string> ObstacleMotionEstimator::ids() const {
  std::vector<std::string> out;
  for (const auto& kv : tracks_) out.push_back(kv.first);
  return out;
}

}  // namespace replan
