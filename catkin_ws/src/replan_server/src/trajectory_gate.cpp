#include "replan_server/trajectory_gate.h"

#include <algorithm>

namespace replan {
namespace server {

TrajectoryGate::TrajectoryGate(const Robot& robot, const ValidatorConfig& config)
    : validator_(robot, config),
      mirror_(std::make_unique<control::TrajectoryBuffer>(config.max_samples + 4096)),
      spare_(std::make_unique<control::TrajectoryBuffer>(config.max_samples + 4096)) {}

void TrajectoryGate::updateTimeline(const ControllerTimeline& t) {
  // A controller that is idle again, or whose clock went back, was restarted: its buffer is its held posture.
  if (timeline_known_ && (t.mode == 0 || t.cycle < timeline_.cycle)) any_accepted_ = false;
  timeline_ = t;
  timeline_known_ = true;
  if (!any_accepted_) {
    mirror_->reset(std::max<int64_t>(t.buffer_end - 1, 0), t.held);
    return;
  }
  if (t.active_trajectory_id == mirror_->trajectoryId() && t.buffer_end < mirror_->endIndex())
    mirror_->truncate(t.buffer_end);
}

void TrajectoryGate::startSignal(bool start) { stopped_ = !start; }

uint64_t TrajectoryGate::rejected() const {
  uint64_t n = 0;
  for (int v = 1; v < kNumVerdicts; ++v) n += counts_[static_cast<size_t>(v)];
  return n;
}

ValidationResult TrajectoryGate::reject(Verdict verdict, const std::string& reason) {
  ++counts_[static_cast<size_t>(verdict)];
  return {verdict, reason};
}

ValidationResult TrajectoryGate::offer(const TrajectoryCandidate& t, int64_t current_cycle) {
  if (!timeline_known_ || timeline_.mode == 0) return reject(Verdict::kNotStarted, "the controller has not started");
  if (stopped_) return reject(Verdict::kNotStarted, "the controller is stopped until the next start signal");
  ValidationResult r = validator_.validate(t, current_cycle, *mirror_);
  if (!r.accepted()) return reject(r.verdict, r.reason);
  // Mirror the controller's splice; keep from the current cycle (older samples are history).
  const int64_t keep_from = std::min(current_cycle, mirror_->endIndex() - 1);
  control::SpliceStatus s;
  if (t.samples.empty()) {
    s = spare_->truncateAtTouchDown(*mirror_, keep_from, std::max(t.start_index, current_cycle + 1), t.id);
  } else {
    s = spare_->splice(*mirror_, keep_from, t.start_index, t.samples.data(), t.samples.size(), t.id,
                       validator_.config().dt);
  }
  if (s != control::SpliceStatus::kOk)
    return reject(Verdict::kMalformed, std::string("does not fit the controller's buffer: ") + control::toString(s));
  std::swap(mirror_, spare_);
  any_accepted_ = true;
  ++counts_[0];
  if (r.reanchored) ++reanchored_;
  return r;
}

}  // namespace server
}  // namespace replan
