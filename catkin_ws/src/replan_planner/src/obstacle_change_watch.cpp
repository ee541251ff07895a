#include "replan_planner/obstacle_change_watch.h"

#include <cmath>

namespace replan {

void ObstacleChangeWatch::observe(const replan_msgs::Obstacles3D& frame, double wall_now) {
  bool changed = frame.obstacles.size() != last_.size();
  std::map<std::string, Seen> now;
  for (const auto& o : frame.obstacles) {
    const auto& q = o.pose;
    Seen s{
        o.shape,
        o.size,
        {q.position.x, q.position.y, q.position.z, q.orientation.x, q.orientation.y, q.orientation.z, q.orientation.w}};
    auto it = last_.find(o.id);
    // The planning thread counts a move of 1e-6 m or more; NaN compares unequal: a change, rejected there.
    bool same = it != last_.end() && it->second.shape == s.shape && it->second.size == s.size;
    for (int i = 0; same && i < 7; ++i) same = std::abs(it->second.p[i] - s.p[i]) < 1e-6;
    changed = changed || !same;
    now[o.id] = std::move(s);
  }
  last_.swap(now);
  if (!changed) return;
  // The stamp is the frame's identity for the planning thread, which takes the frames in this order. The latest one,
  // not the largest: after a frame with a wild stamp the next ones still count.
  changed_stamp_.store(frame.header.stamp.toSec(), std::memory_order_relaxed);
  changed_wall_.store(wall_now, std::memory_order_relaxed);
  changes_.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace replan
