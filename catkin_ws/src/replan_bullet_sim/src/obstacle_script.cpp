#include "replan_bullet_sim/obstacle_script.h"

namespace replan {
namespace sim {

ObstacleScript::ObstacleScript(const Eigen::Isometry3d& initial, std::vector<PoseKeyframe> keyframes)
    : moves_(!keyframes.empty()), keyframes_(std::move(keyframes)) {
  if (keyframes_.empty() || keyframes_.front().t > 0.0)
    keyframes_.insert(keyframes_.begin(), PoseKeyframe{0.0, initial});
}

Eigen::Isometry3d ObstacleScript::poseAt(double t) const {
  if (t <= keyframes_.front().t) return keyframes_.front().pose;
  if (t >= keyframes_.back().t) return keyframes_.back().pose;
  size_t i = 1;
  while (keyframes_[i].t < t) ++i;
  const PoseKeyframe& a = keyframes_[i - 1];
  const PoseKeyframe& b = keyframes_[i];
  const double s = (t - a.t) / (b.t - a.t);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = (1.0 - s) * a.pose.translation() + s * b.pose.translation();
  out.linear() = Eigen::Quaterniond(a.pose.linear()).slerp(s, Eigen::Quaterniond(b.pose.linear())).toRotationMatrix();
  return out;
}

}  // namespace sim
}  // namespace replan
