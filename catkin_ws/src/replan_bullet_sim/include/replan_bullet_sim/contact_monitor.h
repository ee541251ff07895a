/// @file
/// Ground-truth robot–obstacle contacts: which link touches which obstacle, how deep, and how many distinct contact
/// events there were. The ground is not an obstacle. A pair that separates for less than `release_time` and touches
/// again is the same event, so that a foot resting on a box does not count once per solver chatter.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "replan_bullet_sim/simulated_world.h"

namespace replan {
namespace sim {

struct ActiveContact {
  int link = -1;
  int obstacle = -1;
  double depth = 0.0;  ///< deepest point of this step (m)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double since = 0.0;  ///< s, start of the event
};

class ContactMonitor {
 public:
  ContactMonitor(int num_links, int num_obstacles, double release_time = 0.05);
  /// Feeds one physics step's contacts (SimulatedWorld::contacts()). Returns the number of new events.
  /// Real-time safe.
  int update(double t, const std::vector<RobotContact>& contacts);
  /// Pairs in contact at the last update.
  const std::vector<ActiveContact>& active() const { return active_; }
  uint64_t totalEvents() const { return total_events_; }
  double maxDepth() const { return max_depth_; }

 private:
  int num_obstacles_;
  double release_time_;
  std::vector<double> last_touch_;  ///< by link * num_obstacles + obstacle; < 0 when never
  std::vector<double> event_start_;
  std::vector<ActiveContact> active_;
  uint64_t total_events_ = 0;
  double max_depth_ = 0.0;
};

}  // namespace sim
}  // namespace replan
