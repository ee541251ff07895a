/// @file
/// The controller's timeline of φ_lower samples, indexed by the absolute cycle k, with the replacement
/// semantics of joint_trajectory_controller: a new trajectory replaces everything from its start index k0
/// on and the samples before k0 stay exactly as they were.
///
/// A buffer has a fixed capacity reserved at construction and never reallocates. Splicing builds a new
/// buffer from an existing one (the existing one is only read), so a buffer that the 200 Hz loop is
/// playing is never written: the ROS thread fills a spare buffer and hands it over (trajectory_handoff.h).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "replan_control/control_sample.h"

namespace replan {
namespace control {

enum class SpliceStatus {
  kOk,
  kCapacity,     ///< the kept part plus the new samples do not fit
  kInPast,       ///< k0 lies before the first sample that may still change
  kEmptyBase,    ///< the base buffer holds no sample to continue from
  kBadArgument,  ///< dt not positive, or null samples with a non-zero count
};
const char* toString(SpliceStatus s);

class TrajectoryBuffer {
 public:
  /// Reserves `capacity` samples; no later call allocates.
  explicit TrajectoryBuffer(size_t capacity);

  size_t capacity() const { return samples_.capacity(); }
  /// Number of buffered samples.
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  /// Cycle of the first buffered sample.
  int64_t beginIndex() const { return begin_; }
  /// First cycle with no sample.
  int64_t endIndex() const { return begin_ + static_cast<int64_t>(size_); }
  bool contains(int64_t k) const { return k >= begin_ && k < endIndex(); }
  /// Real-time safe. Precondition: contains(k).
  const ControlSample& at(int64_t k) const { return samples_[static_cast<size_t>(k - begin_)]; }
  /// Real-time safe. Precondition: !empty().
  const ControlSample& last() const { return samples_[size_ - 1]; }
  /// The sample the buffer plays at cycle `k`: past its end, or past `end` when that comes first (the loop stopped
  /// playing it there), its last one is held. Real-time safe. Precondition: !empty() and k >= beginIndex().
  const ControlSample& playedAt(int64_t k, int64_t end = INT64_MAX) const {
    const int64_t last = std::max(std::min(end, endIndex()), begin_ + 1) - 1;
    return at(std::min(k, last));
  }
  /// k0 of the splice that produced this buffer (its beginIndex() after reset()).
  int64_t spliceIndex() const { return splice_index_; }
  /// Id of the trajectory spliced in last (0 after reset()).
  uint32_t trajectoryId() const { return trajectory_id_; }

  /// A single sample at cycle `k`, with zero velocity: the posture held before any trajectory.
  void reset(int64_t k, const ControlSample& hold);

  /// This buffer becomes `base` over [keep_from, k0) followed by `samples[0..n)` (n >= 1) from k0 on. When `base`
  /// ends before k0 its last sample is held (zero velocity) up to k0. Velocities from k0 on are central
  /// differences over the result (the sample before k0 included); the samples before k0 are copied unchanged.
  /// keep_from is the oldest cycle that must stay available (the one being played, or the one before it).
  /// Not real-time safe in the sense of cost (copies O(n)), but it never allocates.
  /// `base_end` cuts the base earlier than its own end (the loop stopped playing it there).
  SpliceStatus splice(const TrajectoryBuffer& base, int64_t keep_from, int64_t k0, const ControlSample* samples,
                      size_t n, uint32_t trajectory_id, double dt, int64_t base_end = INT64_MAX);

  /// This buffer becomes `base` from keep_from on, cut after the first double-support sample at or after
  /// `k0`: the step in progress at k0 is finished and the robot then holds that posture. This is what an
  /// empty trajectory means. Never allocates.
  SpliceStatus truncateAtTouchDown(const TrajectoryBuffer& base, int64_t keep_from, int64_t k0, uint32_t trajectory_id,
                                   int64_t base_end = INT64_MAX);

  /// Cuts the buffer at `end` (no-op when end >= endIndex(); keeps at least one sample) and zeroes the
  /// velocity of the new last sample, which is then the held posture.
  void truncate(int64_t end);

 private:
  /// Copies base over [from, to) into this buffer starting at index 0; returns samples copied.
  size_t copyRange(const TrajectoryBuffer& base, int64_t from, int64_t to);

  std::vector<ControlSample> samples_;  ///< capacity fixed at construction; elements [0, size_) valid
  size_t size_ = 0;
  int64_t begin_ = 0;
  int64_t splice_index_ = 0;
  uint32_t trajectory_id_ = 0;
};

}  // namespace control
}  // namespace replan
