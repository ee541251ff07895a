#include "replan_control/trajectory_handoff.h"

#include <algorithm>

namespace replan {
namespace control {

TrajectoryHandoff::TrajectoryHandoff(size_t capacity, int pool_size) {
  const int n = std::max(pool_size, 4);
  for (int i = 0; i < n; ++i) pool_.push_back(std::make_unique<TrajectoryBuffer>(capacity));
  generation_.assign(n, 0);
  base_generation_.assign(n, 0);
  owner_.assign(n, Owner::kFree);
  owner_[0] = Owner::kLoop;
}

void TrajectoryHandoff::initialize(int64_t k, const ControlSample& hold) {
  pool_[static_cast<size_t>(active_)]->reset(k, hold);
  generation_[static_cast<size_t>(active_)] = next_generation_++;
}

int TrajectoryHandoff::indexOf(const TrajectoryBuffer* b) const {
  for (size_t i = 0; i < pool_.size(); ++i)
    if (pool_[i].get() == b) return static_cast<int>(i);
  return -1;
}

TrajectoryBuffer* TrajectoryHandoff::acquireSpare() {
  collect();
  for (size_t i = 0; i < pool_.size(); ++i) {
    if (owner_[i] == Owner::kFree) {
      owner_[i] = Owner::kFilling;
      return pool_[i].get();
    }
  }
  return nullptr;
}

void TrajectoryHandoff::release(TrajectoryBuffer* spare) {
  const int i = indexOf(spare);
  if (i >= 0 && owner_[static_cast<size_t>(i)] == Owner::kFilling) owner_[static_cast<size_t>(i)] = Owner::kFree;
}

void TrajectoryHandoff::submit(TrajectoryBuffer* filled) {
  const int i = indexOf(filled);
  if (i < 0) return;
  const size_t idx = static_cast<size_t>(i);
  // Withdraw a buffer the loop has not taken yet: the new one contains it (it was spliced onto it), so
  // the new one continues whatever the withdrawn one continued.
  const int withdrawn = pending_.exchange(-1, std::memory_order_acq_rel);
  if (withdrawn >= 0) {
    base_generation_[idx] = base_generation_[static_cast<size_t>(withdrawn)];
    owner_[static_cast<size_t>(withdrawn)] = Owner::kFree;
  } else {
    base_generation_[idx] = generation_[static_cast<size_t>(latest_)];
  }
  generation_[idx] = next_generation_++;
  owner_[idx] = Owner::kLoop;
  latest_ = i;
  pending_.store(i, std::memory_order_release);
}

size_t TrajectoryHandoff::collect() {
  size_t refused = 0;
  Retired r;
  while (retired_.pop(&r)) {
    owner_[static_cast<size_t>(r.index)] = Owner::kFree;
    if (r.refused) {
      ++refused;
      // The loop kept its active buffer: new trajectories must be spliced onto that one. When the refused
      // buffer is the latest, no hand-over is outstanding, so the active buffer cannot change under us.
      if (r.index == latest_) latest_ = published_active_.load(std::memory_order_acquire);
    }
  }
  return refused;
}

const TrajectoryBuffer* TrajectoryHandoff::takePending() {
  if (retired_.full()) return nullptr;
  if (pending_.load(std::memory_order_relaxed) < 0) return nullptr;
  const int i = pending_.exchange(-1, std::memory_order_acq_rel);
  return i >= 0 ? pool_[static_cast<size_t>(i)].get() : nullptr;
}

bool TrajectoryHandoff::continuesActive(const TrajectoryBuffer* pending) const {
  const int i = indexOf(pending);
  return i >= 0 && base_generation_[static_cast<size_t>(i)] == generation_[static_cast<size_t>(active_)];
}

void TrajectoryHandoff::adopt(const TrajectoryBuffer* pending) {
  const int i = indexOf(pending);
  retired_.push({active_, false});
  active_ = i;
  published_active_.store(i, std::memory_order_release);
}

void TrajectoryHandoff::refuse(const TrajectoryBuffer* pending) { retired_.push({indexOf(pending), true}); }

}  // namespace control
}  // namespace replan
