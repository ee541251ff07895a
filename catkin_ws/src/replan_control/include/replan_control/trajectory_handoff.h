/// @file
/// Lock-free hand-over of trajectory buffers between the ROS thread and the 200 Hz loop.
///
/// A fixed pool of TrajectoryBuffer (preallocated at construction). The ROS thread fills a spare buffer
/// from the latest timeline and publishes it in a one-slot mailbox (atomic exchange). The loop takes it at
/// the start of a cycle, adopts it (the previous active buffer goes to a retired ring) or refuses it (it
/// goes to the retired ring itself). The ROS thread returns retired buffers to the pool: nothing is freed
/// or allocated by the loop, and neither side ever waits for the other.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "replan_control/spsc_ring.h"
#include "replan_control/trajectory_buffer.h"

namespace replan {
namespace control {

class TrajectoryHandoff {
 public:
  /// `pool_size` buffers of `capacity` samples each (at least 4: active, pending, one retired, one spare).
  TrajectoryHandoff(size_t capacity, int pool_size = 4);

  // ---- Non-real-time side: one thread only (the ROS thread). ----

  /// Before the loop runs: the active buffer holds `hold` at cycle k.
  void initialize(int64_t k, const ControlSample& hold);
  /// The newest timeline handed to the loop (pending or active): what a new trajectory is spliced onto.
  const TrajectoryBuffer& latest() const { return *pool_[static_cast<size_t>(latest_)]; }
  /// True when latest() is the buffer the loop plays (no hand-over outstanding).
  bool latestIsActive() const { return latest_ == published_active_.load(std::memory_order_acquire); }
  /// A free buffer to fill, or nullptr when the pool is exhausted. Collects retired buffers first.
  TrajectoryBuffer* acquireSpare();
  /// Hands a filled spare to the loop; a buffer still waiting in the mailbox is superseded and freed.
  void submit(TrajectoryBuffer* filled);
  /// Gives back a spare that was not submitted.
  void release(TrajectoryBuffer* spare);
  /// Returns retired buffers to the pool. Returns how many of them the loop had refused.
  size_t collect();
  /// The buffer the loop plays now. Valid until the next collect() on the calling (non-real-time) thread.
  const TrajectoryBuffer& publishedActive() const {
    return *pool_[static_cast<size_t>(published_active_.load(std::memory_order_acquire))];
  }

  // ---- Real-time side: the loop thread only. All real-time safe. ----

  const TrajectoryBuffer& active() const { return *pool_[static_cast<size_t>(active_)]; }
  /// The pending buffer, or nullptr. Takes it only when there is room to retire one buffer afterwards;
  /// every non-null result must be passed to adopt() or refuse() in the same cycle.
  const TrajectoryBuffer* takePending();
  /// True when `pending` was built on the active buffer (and not on a buffer the loop refused).
  bool continuesActive(const TrajectoryBuffer* pending) const;
  void adopt(const TrajectoryBuffer* pending);
  void refuse(const TrajectoryBuffer* pending);

 private:
  struct Retired {
    int index = -1;
    bool refused = false;
  };
  enum class Owner : uint8_t { kFree, kLoop, kFilling };
  int indexOf(const TrajectoryBuffer* b) const;

  std::vector<std::unique_ptr<TrajectoryBuffer>> pool_;
  // Written by the non-real-time side before the buffer is published, read by the loop after taking it.
  std::vector<uint64_t> generation_;
  std::vector<uint64_t> base_generation_;
  std::vector<Owner> owner_;  ///< non-real-time side only
  uint64_t next_generation_ = 1;
  int latest_ = 0;  ///< non-real-time side only
  int active_ = 0;  ///< loop only
  std::atomic<int> published_active_{0};
  std::atomic<int> pending_{-1};
  SpscRing<Retired, 16> retired_;
};

}  // namespace control
}  // namespace replan
