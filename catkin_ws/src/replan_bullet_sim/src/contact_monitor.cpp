#include "replan_bullet_sim/contact_monitor.h"

namespace replan {
namespace sim {

ContactMonitor::ContactMonitor(int num_links, int num_obstacles, double release_time)
    : num_obstacles_(num_obstacles),
      release_time_(release_time),
      last_touch_(static_cast<size_t>(num_links) * num_obstacles, -1.0),
      event_start_(last_touch_.size(), 0.0) {
  active_.reserve(last_touch_.size());
}

int ContactMonitor::update(double t, const std::vector<RobotContact>& contacts) {
  active_.clear();
  int new_events = 0;
  for (const RobotContact& c : contacts) {
    if (c.obstacle < 0 || c.obstacle >= num_obstacles_ || c.link < 0) continue;
    const size_t key = static_cast<size_t>(c.link) * num_obstacles_ + c.obstacle;
    if (key >= last_touch_.size()) continue;
    ActiveContact* a = nullptr;
    for (ActiveContact& x : active_) {
      if (x.link == c.link && x.obstacle == c.obstacle) a = &x;
    }
    if (!a) {
      if (last_touch_[key] < 0.0 || t - last_touch_[key] > release_time_) {
        ++new_events;
        event_start_[key] = t;
      }
      last_touch_[key] = t;
      active_.push_back(ActiveContact{c.link, c.obstacle, c.depth, c.position, event_start_[key]});
      a = &active_.back();
    }
    if (c.depth >= a->depth) {
      a->depth = c.depth;
      a->position = c.position;
    }
    if (c.depth > max_depth_) max_depth_ = c.depth;
  }
  total_events_ += new_events;
  return new_events;
}

}  // namespace sim
}  // namespace replan
