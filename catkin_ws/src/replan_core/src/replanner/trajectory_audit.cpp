#include "replan_core/replanner/trajectory_audit.h"

#include <cmath>
#include <sstream>

#include "replan_core/swept_volume/sampled_motion_checker.h"

namespace replan {
namespace {

bool finiteSample(const LowerBodySample& s) {
  for (double q : s.q) {
    if (!std::isfinite(q)) return false;
  }
  return s.base.matrix().allFinite();
}

double maxJointDifference(const LowerBodySample& a, const LowerBodySample& b, int* joint) {
  double worst = 0.0;
  for (size_t j = 0; j < a.q.size(); ++j) {
    const double d = std::abs(a.q[j] - b.q[j]);
    if (d > worst) {
      worst = d;
      *joint = static_cast<int>(j);
    }
  }
  return worst;
}

}  // namespace

bool TrajectoryAuditParameters::validate(std::string* error) const {
  if (!(period > 0.0 && period <= 0.1) || !(splice_joint_tolerance > 0.0) || !(splice_base_tolerance > 0.0) ||
      !(rest_base_tolerance >= splice_base_tolerance) || !(splice_base_turn_tolerance > 0.0) ||
      !(rest_base_turn_tolerance >= splice_base_turn_tolerance) || !(max_joint_step > 0.0) || !(max_base_step > 0.0)) {
    if (error)
      *error =
          "trajectory audit: period must be in (0, 0.1] s, every tolerance > 0, rest_base_tolerance >= "
          "splice_base_tolerance, rest_base_turn_tolerance >= splice_base_turn_tolerance";
    return false;
  }
  return true;
}

const char* toString(AuditVerdict v) {
  switch (v) {
    case AuditVerdict::kOk:
      return "ok";
    case AuditVerdict::kMalformed:
      return "malformed";
    case AuditVerdict::kCollides:
      return "collides";
    case AuditVerdict::kJump:
      return "jump between samples";
    case AuditVerdict::kStepIndexBackwards:
      return "step index not consecutive";
    case AuditVerdict::kRewritesPast:
      return "rewrites the past";
    case AuditVerdict::kDiscontinuous:
      return "discontinuous at k0";
  }
  return "?";
}

TrajectoryAudit::TrajectoryAudit(std::shared_ptr<const RobotBodies> bodies, const TrajectoryAuditParameters& params)
    : bodies_(std::move(bodies)), params_(params) {}

AuditResult TrajectoryAudit::checkSamples(const LowerBodyTrajectory& t) const {
  std::ostringstream os;
  int last_step = -1;
  for (size_t i = 0; i < t.samples.size(); ++i) {
    const LowerBodySample& s = t.samples[i];
    const int64_t k = t.start_index + static_cast<int64_t>(i);
    if (!finiteSample(s)) {
      os << "non-finite sample at k=" << k;
      return {AuditVerdict::kMalformed, os.str()};
    }
    // Steps are taken one after the other: the index of the step in progress never goes back and never skips
    // one (-1 while standing between them).
    if (s.step_index >= 0) {
      if (last_step >= 0 && (s.step_index < last_step || s.step_index > last_step + 1)) {
        os << "step index " << last_step << " -> " << s.step_index << " at k=" << k;
        return {AuditVerdict::kStepIndexBackwards, os.str()};
      }
      last_step = s.step_index;
    }
    if (i == 0) continue;
    int joint = -1;
    const double dq = maxJointDifference(t.samples[i - 1], s, &joint);
    const double db = (s.base.translation() - t.samples[i - 1].base.translation()).norm();
    if (dq > params_.max_joint_step || db > params_.max_base_step) {
      os << "at k=" << k << ": joint " << joint << " moves " << dq << " rad, base " << db << " m in one sample";
      return {AuditVerdict::kJump, os.str()};
    }
  }
  return {};
}

AuditResult TrajectoryAudit::checkSplice(const LowerBodyTrajectory& t) const {
  if (!in_effect_) return {};
  const LowerBodyTrajectory& prev = *in_effect_;
  std::ostringstream os;
  if (t.start_index < prev.start_index) {
    os << "k0=" << t.start_index << " before the start " << prev.start_index << " of the trajectory in effect";
    return {AuditVerdict::kRewritesPast, os.str()};
  }
  // Past its end, the trajectory in effect holds its last sample (it ends at rest).
  const LowerBodySample& old = prev.contains(t.start_index) ? prev.at(t.start_index) : prev.samples.back();
  int joint = -1;
  const double dq = maxJointDifference(old, t.samples.front(), &joint);
  const double db = (old.base.translation() - t.samples.front().base.translation()).norm();
  const double turn = Eigen::AngleAxisd(old.base.linear().transpose() * t.samples.front().base.linear()).angle();
  const bool from_rest = t.start_index >= prev.endIndex() - 1 && old.support == SupportPhase::kDouble &&
                         t.samples.front().support == SupportPhase::kDouble;
  const double base_tolerance = from_rest ? params_.rest_base_tolerance : params_.splice_base_tolerance;
  const double turn_tolerance = from_rest ? params_.rest_base_turn_tolerance : params_.splice_base_turn_tolerance;
  if (dq > params_.splice_joint_tolerance || db > base_tolerance || turn > turn_tolerance) {
    os << "at k0=" << t.start_index << ": joint " << joint << " differs by " << dq << " rad, base by " << db
       << " m and " << turn << " rad";
    return {AuditVerdict::kDiscontinuous, os.str()};
  }
  return {};
}

AuditResult TrajectoryAudit::check(const LowerBodyTrajectory& t, const OccupancyMap& map) {
  ++checked_;
  AuditResult r;
  if (t.samples.empty() || !(std::abs(t.dt - 0.005) < 1e-9)) {
    r = {AuditVerdict::kMalformed, t.samples.empty() ? "no samples" : "dt is not 5 ms"};
  } else {
    r = checkSamples(t);
  }
  if (r.verdict == AuditVerdict::kOk) r = checkSplice(t);
  if (r.verdict == AuditVerdict::kOk) {
    const SampledMotionChecker checker(bodies_, map.fclTree());
    const double duration = t.dt * static_cast<double>(t.samples.size() - 1);
    double t_hit = -1.0;
    std::string body;
    if (checker.collides(t, 0.0, duration, params_.period, true, &t_hit, &body)) {
      std::ostringstream os;
      os << body
         << " touches an occupied cell at k=" << t.start_index + static_cast<int64_t>(std::floor(t_hit / t.dt + 1e-9));
      r = {AuditVerdict::kCollides, os.str()};
    }
  }
  if (r.verdict != AuditVerdict::kMalformed) in_effect_ = t;
  ++counts_[static_cast<int>(r.verdict)];
  return r;
}

}  // namespace replan
