#include "replan_control/trajectory_buffer.h"

#include <algorithm>

namespace replan {
namespace control {

const char* toString(SpliceStatus s) {
  switch (s) {
    case SpliceStatus::kOk:
      return "ok";
    case SpliceStatus::kCapacity:
      return "buffer capacity exceeded";
    case SpliceStatus::kInPast:
      return "start index before the first replaceable cycle";
    case SpliceStatus::kEmptyBase:
      return "no sample to continue from";
    case SpliceStatus::kBadArgument:
      return "bad argument";
  }
  return "?";
}

TrajectoryBuffer::TrajectoryBuffer(size_t capacity) {
  // resize (not reserve) so that later writes are plain assignments into constructed elements.
  samples_.resize(std::max<size_t>(capacity, 1));
  samples_.shrink_to_fit();
}

void TrajectoryBuffer::reset(int64_t k, const ControlSample& hold) {
  samples_[0] = hold;
  samples_[0].v.fill(0.0);
  size_ = 1;
  begin_ = k;
  splice_index_ = k;
  trajectory_id_ = 0;
}

size_t TrajectoryBuffer::copyRange(const TrajectoryBuffer& base, int64_t from, int64_t to) {
  size_t n = 0;
  for (int64_t k = from; k < to; ++k) samples_[n++] = base.at(k);
  return n;
}

SpliceStatus TrajectoryBuffer::splice(const TrajectoryBuffer& base, int64_t keep_from, int64_t k0,
                                      const ControlSample* samples, size_t n, uint32_t trajectory_id, double dt,
                                      int64_t base_end) {
  if (dt <= 0.0 || n == 0 || samples == nullptr || &base == this) return SpliceStatus::kBadArgument;
  if (base.empty()) return SpliceStatus::kEmptyBase;
  const int64_t end = std::max(std::min(base_end, base.endIndex()), base.beginIndex() + 1);
  const int64_t first = std::max(keep_from, base.beginIndex());
  if (k0 < first) return SpliceStatus::kInPast;
  if (static_cast<uint64_t>(k0 - first) + n > samples_.size()) return SpliceStatus::kCapacity;

  // The kept part, unchanged; past the base's end its last posture is held (zero velocity) up to k0.
  size_t count = 0;
  for (int64_t k = first; k < k0; ++k) {
    samples_[count] = base.playedAt(k, end);
    if (k >= end) samples_[count].v.fill(0.0);
    ++count;
  }
  for (size_t i = 0; i < n; ++i) {
    samples_[count] = samples[i];
    samples_[count].trajectory_id = trajectory_id;
    ++count;
  }
  begin_ = first;
  size_ = count;
  splice_index_ = k0;
  trajectory_id_ = trajectory_id;

  // Feed-forward velocities from k0 on, using the kept sample before k0; that sample is not rewritten.
  const size_t i0 = static_cast<size_t>(k0 - begin_);
  for (size_t i = i0; i < size_; ++i) {
    const size_t prev = i > 0 ? i - 1 : i;
    const size_t next = i + 1 < size_ ? i + 1 : i;
    const double span = dt * static_cast<double>(next - prev);
    for (int j = 0; j < kLegJoints; ++j)
      samples_[i].v[j] = span > 0.0 ? (samples_[next].q[j] - samples_[prev].q[j]) / span : 0.0;
  }
  return SpliceStatus::kOk;
}

SpliceStatus TrajectoryBuffer::truncateAtTouchDown(const TrajectoryBuffer& base, int64_t keep_from, int64_t k0,
                                                   uint32_t trajectory_id, int64_t base_end) {
  if (&base == this) return SpliceStatus::kBadArgument;
  if (base.empty()) return SpliceStatus::kEmptyBase;
  const int64_t end = std::max(std::min(base_end, base.endIndex()), base.beginIndex() + 1);
  const int64_t first = std::max(keep_from, base.beginIndex());
  if (k0 < first) return SpliceStatus::kInPast;
  int64_t cut = end;
  for (int64_t k = std::max(k0, base.beginIndex()); k < end; ++k) {
    if (base.at(k).support == 0) {
      cut = k + 1;
      break;
    }
  }
  if (static_cast<uint64_t>(std::max<int64_t>(cut - first, 1)) > samples_.size()) return SpliceStatus::kCapacity;
  size_t count = first < cut ? copyRange(base, first, cut) : 0;
  if (count == 0) {
    samples_[count++] = base.at(end - 1);
    begin_ = std::max(first, end);
  } else {
    begin_ = first;
  }
  size_ = count;
  samples_[size_ - 1].v.fill(0.0);
  splice_index_ = k0;
  trajectory_id_ = trajectory_id;
  return SpliceStatus::kOk;
}

void TrajectoryBuffer::truncate(int64_t end) {
  if (size_ == 0 || end >= endIndex()) return;
  size_ = static_cast<size_t>(std::max<int64_t>(end - begin_, 1));
  samples_[size_ - 1].v.fill(0.0);
}

}  // namespace control
}  // namespace replan
