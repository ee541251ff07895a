/// @file
/// Tells the planning thread that an obstacle frame that changes something waits behind it (ROS types: part of
/// replan_core_ros). The node feeds it every obstacles_3d frame from a second subscription on a thread of its own,
/// and the replanner polls it to end its optional searches early (Replanner::setPreemption): otherwise the reaction
/// to that frame would wait for their whole budget.
#pragma once

#include <replan_msgs/Obstacles3D.h>
#include <ros/time.h>

#include <atomic>
#include <map>
#include <string>

namespace replan {

class ObstacleChangeWatch {
 public:
  /// `max_wait` (s, wall clock): a changed frame that the planning thread has not taken this long after it arrived
  /// was dropped from its queue (a newer one replaced it) or is never coming; it stops counting as waiting.
  explicit ObstacleChangeWatch(double max_wait = 0.5) : max_wait_(max_wait) {}

  /// Watch thread only, for every frame in arrival order; `wall_now` in seconds. A frame that moves, adds, removes or
  /// reshapes an obstacle relative to the previous frame (or is unreadable: the planning thread rejects it, quickly)
  /// waits until the planning thread takes a frame stamped as late, or max_wait has passed.
  void observe(const replan_msgs::Obstacles3D& frame, double wall_now);
  /// Planning thread: it is taking the frame stamped `stamp`, whose header it accepted (stamps that never go back,
  /// none in the future). Real-time safe.
  void taken(const ros::Time& stamp) { taken_stamp_.store(stamp.toSec(), std::memory_order_relaxed); }
  /// Any thread: a changed frame waits. Real-time safe: two atomic loads.
  bool waiting(double wall_now) const {
    return changed_stamp_.load(std::memory_order_relaxed) > taken_stamp_.load(std::memory_order_relaxed) &&
           wall_now - changed_wall_.load(std::memory_order_relaxed) < max_wait_;
  }
  /// Frames that changed something (watch thread's count).
  uint64_t changes() const { return changes_.load(std::memory_order_relaxed); }

 private:
  struct Seen {
    uint8_t shape;
    std::vector<double> size;
    double p[7];
  };
  const double max_wait_;
  std::map<std::string, Seen> last_;  // watch thread only
  std::atomic<double> changed_stamp_{-1.0}, changed_wall_{-1e30}, taken_stamp_{-1.0};
  std::atomic<uint64_t> changes_{0};
};

}  // namespace replan
