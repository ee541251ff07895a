/// @file
/// The server's side of the timeline: what it knows of the controller (cycle, mode, buffer end, the held
/// posture), a mirror of the controller's buffer, the validator, and the counters of every verdict.
/// Accepted trajectories are spliced into the mirror exactly as the controller splices them, so the next
/// trajectory's continuity is checked against what the controller will really play.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "replan_control/trajectory_buffer.h"
#include "replan_server/trajectory_validator.h"

namespace replan {
namespace server {

/// What the controller last said about itself (replan_msgs/ControllerState).
struct ControllerTimeline {
  uint8_t mode = 0;  ///< ControllerState.MODE_*
  int64_t cycle = 0;
  int64_t buffer_end = 0;
  uint32_t active_trajectory_id = 0;
  control::ControlSample held;  ///< the posture held at buffer_end - 1
};

class TrajectoryGate {
 public:
  TrajectoryGate(const Robot& robot, const ValidatorConfig& config);

  /// A new controller state. Before any accepted trajectory the mirror is the controller's held posture;
  /// when the controller reports our latest trajectory cut short (a stop), the mirror is cut too; a restarted
  /// controller (idle again, or its cycle went back) resets the mirror to its held posture.
  void updateTimeline(const ControllerTimeline& timeline);
  bool timelineKnown() const { return timeline_known_; }
  const ControllerTimeline& timeline() const { return timeline_; }

  /// The start signal as relayed: STOP makes the controller refuse trajectories until the next START.
  void startSignal(bool start);

  /// Validates against the mirror at the controller's estimated current cycle; on acceptance the mirror
  /// takes the trajectory. Every verdict is counted.
  ValidationResult offer(const TrajectoryCandidate& t, int64_t current_cycle);
  /// Counts a rejection decided before validation (e.g. a message that could not be converted).
  ValidationResult reject(Verdict verdict, const std::string& reason);

  const control::TrajectoryBuffer& mirror() const { return *mirror_; }
  uint64_t accepted() const { return counts_[0]; }
  uint64_t rejected() const;
  /// Accepted walks from rest whose base was re-anchored (ValidationResult::reanchored).
  uint64_t reanchored() const { return reanchored_; }
  const std::array<uint64_t, kNumVerdicts>& counts() const { return counts_; }
  const TrajectoryValidator& validator() const { return validator_; }

 private:
  TrajectoryValidator validator_;
  std::unique_ptr<control::TrajectoryBuffer> mirror_, spare_;
  ControllerTimeline timeline_;
  bool timeline_known_ = false;
  bool stopped_ = false;
  bool any_accepted_ = false;
  std::array<uint64_t, kNumVerdicts> counts_{};
  uint64_t reanchored_ = 0;
};

}  // namespace server
}  // namespace replan
