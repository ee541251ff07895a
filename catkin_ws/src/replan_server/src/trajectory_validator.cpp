#include "replan_server/trajectory_validator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "replan_core/environment/obstacle_shape.h"
#include "replan_core/gait/support_polygon.h"

namespace replan {
namespace server {

using control::ControlSample;
using control::kLegJoints;

const char* toString(Verdict v) {
  switch (v) {
    case Verdict::kAccepted:
      return "accepted";
    case Verdict::kMalformed:
      return "malformed";
    case Verdict::kJointLimits:
      return "joint limits";
    case Verdict::kTooLate:
      return "too late";
    case Verdict::kDiscontinuous:
      return "discontinuous";
    case Verdict::kNotAtRest:
      return "not at rest";
    case Verdict::kNotStarted:
      return "not started";
  }
  return "?";
}

TrajectoryValidator::TrajectoryValidator(const Robot& robot, const ValidatorConfig& config)
    : robot_(robot), config_(config), joint_names_(robot.legJointNames()) {
  for (int s = 0; s < 2; ++s) {
    for (int i = 0; i < 6; ++i) {
      lower_[static_cast<size_t>(6 * s + i)] = robot.legs[s].lower()[i];
      upper_[static_cast<size_t>(6 * s + i)] = robot.legs[s].upper()[i];
    }
  }
}

void TrajectoryValidator::solePoses(const ControlSample& s, Eigen::Isometry3d soles[2]) const {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = s.base_position;
  base.linear() = s.base_orientation.normalized().toRotationMatrix();
  for (int side = 0; side < 2; ++side) {
    Vector6d q;
    for (int i = 0; i < 6; ++i) q[i] = s.q[static_cast<size_t>(6 * side + i)];
    soles[side] = base * robot_.legs[side].forward(q);
  }
}

ValidationResult TrajectoryValidator::malformed(const TrajectoryCandidate& t) const {
  auto bad = [](const std::string& why) { return ValidationResult{Verdict::kMalformed, why}; };
  if (t.frame_id != config_.frame_id) return bad("frame_id '" + t.frame_id + "' is not '" + config_.frame_id + "'");
  if (t.start_index < 0) return bad("negative start index " + std::to_string(t.start_index));
  if (t.samples.empty()) return {};
  if (!(std::abs(t.dt - config_.dt) < 1e-9))
    return bad("dt " + std::to_string(t.dt) + " s is not the controller period " + std::to_string(config_.dt));
  if (t.joint_names != joint_names_) return bad("joint names are not the robot's 12 leg joints in chain order");
  if (t.samples.size() > config_.max_samples)
    return bad(std::to_string(t.samples.size()) + " samples, more than the buffer's " +
               std::to_string(config_.max_samples));
  int previous_step = t.samples.front().step_index;
  for (size_t i = 0; i < t.samples.size(); ++i) {
    const ControlSample& s = t.samples[i];
    for (int j = 0; j < kLegJoints; ++j)
      if (!std::isfinite(s.q[static_cast<size_t>(j)]))
        return bad("sample " + std::to_string(i) + ": joint " + joint_names_[static_cast<size_t>(j)] +
                   " is not finite");
    if (!s.base_position.allFinite() || !s.base_orientation.coeffs().allFinite() || !s.com.allFinite() ||
        !s.zmp.allFinite())
      return bad("sample " + std::to_string(i) + ": base pose, CoM or ZMP is not finite");
    if (std::abs(s.base_orientation.norm() - 1.0) > kQuaternionNormTolerance)
      return bad("sample " + std::to_string(i) + ": base orientation is not a unit quaternion");
    if (s.support > 2) return bad("sample " + std::to_string(i) + ": unknown support phase");
    // Step indices run consecutively: the same step, the next one, or standing (-1) in between.
    const int step = s.step_index;
    if (step < -1 || (step != previous_step && step != -1 && previous_step != -1 && step != previous_step + 1))
      return bad("sample " + std::to_string(i) + ": step index jumps from " + std::to_string(previous_step) + " to " +
                 std::to_string(step));
    if (step != -1) previous_step = step;
  }
  return {};
}

ValidationResult TrajectoryValidator::limits(const TrajectoryCandidate& t) const {
  for (size_t i = 0; i < t.samples.size(); ++i) {
    for (size_t j = 0; j < static_cast<size_t>(kLegJoints); ++j) {
      const double q = t.samples[i].q[j];
      if (q < lower_[j] - config_.limit_tolerance || q > upper_[j] + config_.limit_tolerance) {
        std::ostringstream os;
        os << "sample " << i << ": " << joint_names_[j] << " = " << q << " rad outside [" << lower_[j] << ", "
           << upper_[j] << "]";
        return {Verdict::kJointLimits, os.str()};
      }
    }
  }
  return {};
}

ValidationResult TrajectoryValidator::continuity(const TrajectoryCandidate& t,
                                                 const control::TrajectoryBuffer& buffer) const {
  if (buffer.empty()) return {};
  const int64_t k0 = t.start_index;
  // Past the buffer's end the controller holds its last sample: that is what k0 continues.
  const ControlSample& old = k0 < buffer.beginIndex() ? buffer.last() : buffer.playedAt(k0);
  const ControlSample& next = t.samples.front();
  double worst_gap = 0.0;
  const int worst = largestJointGap(old, next, &worst_gap);
  std::ostringstream os;
  if (worst_gap > config_.continuity_tolerance) {
    os << "at k0 = " << k0 << " " << joint_names_[worst] << " jumps " << worst_gap << " rad from the buffer (tolerance "
       << config_.continuity_tolerance << ")";
    return {Verdict::kDiscontinuous, os.str()};
  }
  const double base_gap = (next.base_position - old.base_position).norm();
  const double turn = next.base_orientation.angularDistance(old.base_orientation);
  if (base_gap <= config_.base_continuity_tolerance && turn <= config_.base_orientation_continuity_tolerance) return {};
  // The controller holds a rest posture at k0 and the new trajectory starts from double support: a walk from rest.
  const bool from_rest = k0 >= buffer.endIndex() - 1 && old.support == 0 && next.support == 0;
  const double max_gap = from_rest ? config_.rest_base_continuity_tolerance : config_.base_continuity_tolerance;
  const double max_turn =
      from_rest ? config_.rest_base_orientation_tolerance : config_.base_orientation_continuity_tolerance;
  const char* when = from_rest ? " from rest" : " while walking";
  if (base_gap > max_gap) {
    os << "at k0 = " << k0 << " the base jumps " << base_gap << " m from the buffer (tolerance " << max_gap << when
       << ")";
    return {Verdict::kDiscontinuous, os.str()};
  }
  if (turn > max_turn) {
    os << "at k0 = " << k0 << " the base turns " << turn << " rad from the buffer (tolerance " << max_turn << when
       << ")";
    return {Verdict::kDiscontinuous, os.str()};
  }
  os << "a walk from rest re-anchored: at k0 = " << k0 << " the base starts " << base_gap << " m / " << turn
     << " rad from the held posture (tolerance " << max_gap << " m / " << max_turn << " rad)";
  ValidationResult r{Verdict::kAccepted, os.str()};
  r.reanchored = true;
  return r;
}

ValidationResult TrajectoryValidator::atRest(const TrajectoryCandidate& t) const {
  auto bad = [](const std::string& why) { return ValidationResult{Verdict::kNotAtRest, why}; };
  const ControlSample& last = t.samples.back();
  if (last.support != 0) return bad("the last sample is not in double support");
  const size_t n = t.samples.size();
  const size_t first =
      n > static_cast<size_t>(config_.rest_samples) ? n - static_cast<size_t>(config_.rest_samples) : 0;
  for (size_t i = first + 1; i < n; ++i) {
    const ControlSample& a = t.samples[i - 1];
    const ControlSample& b = t.samples[i];
    for (size_t j = 0; j < static_cast<size_t>(kLegJoints); ++j) {
      const double speed = std::abs(b.q[j] - a.q[j]) / config_.dt;
      if (speed > config_.rest_joint_velocity) {
        std::ostringstream os;
        os << joint_names_[j] << " still moves at " << speed << " rad/s " << (n - i) << " samples before the end";
        return bad(os.str());
      }
    }
    const double com_speed = (b.com - a.com).norm() / config_.dt;
    if (com_speed > config_.rest_com_velocity) {
      std::ostringstream os;
      os << "the CoM still moves at " << com_speed << " m/s " << (n - i) << " samples before the end";
      return bad(os.str());
    }
  }
  Eigen::Isometry3d soles[2];
  solePoses(last, soles);
  if (std::abs(soles[0].translation().z() - soles[1].translation().z()) > config_.rest_sole_height_difference)
    return bad("the soles are not on the same floor at the end");
  std::vector<Eigen::Vector2d> corners;
  const double hl = 0.5 * robot_.config.sole_length, hw = 0.5 * robot_.config.sole_width;
  for (const auto& sole : soles)
    for (double sx : {-hl, hl})
      for (double sy : {-hw, hw}) corners.push_back((sole * Eigen::Vector3d(sx, sy, 0.0)).head<2>());
  if (!insideConvexHull(corners, last.com.head<2>(), config_.com_support_margin)) {
    std::ostringstream os;
    os << "the final CoM (" << last.com.x() << ", " << last.com.y() << ") is not over the feet";
    return bad(os.str());
  }
  return {};
}

ValidationResult TrajectoryValidator::validate(const TrajectoryCandidate& t, int64_t current_cycle,
                                               const control::TrajectoryBuffer& buffer) const {
  ValidationResult r = malformed(t);
  if (!r.accepted() || t.samples.empty()) return r;
  r = limits(t);
  if (!r.accepted()) return r;
  if (t.start_index < current_cycle + config_.start_margin_cycles) {
    return {Verdict::kTooLate, "start index " + std::to_string(t.start_index) + " is not " +
                                   std::to_string(config_.start_margin_cycles) + " cycles after the controller's " +
                                   std::to_string(current_cycle)};
  }
  r = continuity(t, buffer);
  if (!r.accepted()) return r;
  const ValidationResult rest = atRest(t);
  return rest.accepted() ? r : rest;
}

bool insideConvexHull(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& p, double margin) {
  if (points.size() < 3) return false;
  const std::vector<Eigen::Vector2d> hull = convexHull(points);
  return hull.size() >= 3 && polygonMargin(hull, p) >= margin;
}

}  // namespace server
}  // namespace replan
