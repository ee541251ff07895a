/// @file
/// The scripted motion of a kinematic obstacle: poses at times, linear in between (slerp for the orientation),
/// held after the last one. Before the first keyframe the obstacle moves linearly from its initial pose at t = 0.
#pragma once

#include <Eigen/Geometry>
#include <vector>

namespace replan {
namespace sim {

struct PoseKeyframe {
  double t = 0.0;  ///< s, scenario time
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

class ObstacleScript {
 public:
  ObstacleScript() = default;
  /// `keyframes` must have increasing times (checked by the scenario loader).
  ObstacleScript(const Eigen::Isometry3d& initial, std::vector<PoseKeyframe> keyframes);
  bool moves() const { return moves_; }
  /// Pose at scenario time t. Real-time safe.
  Eigen::Isometry3d poseAt(double t) const;

 private:
  bool moves_ = false;
  std::vector<PoseKeyframe> keyframes_ = {
      PoseKeyframe()};  ///< never empty; with the initial pose at t = 0 prepended when the script starts later
};

}  // namespace sim
}  // namespace replan
