#include "replan_bullet_sim/obstacle_overrides.h"

#include <algorithm>
#include <cmath>

#include "replan_core/environment/obstacle_shape.h"

namespace replan {
namespace sim {

const char* toString(OverrideStatus s) {
  switch (s) {
    case OverrideStatus::kOk:
      return "ok";
    case OverrideStatus::kWrongFrame:
      return "not in the world frame";
    case OverrideStatus::kUnknownObstacle:
      return "unknown obstacle id";
    case OverrideStatus::kNonFinitePose:
      return "non-finite pose";
    case OverrideStatus::kNotUnitQuaternion:
      return "orientation is not a unit quaternion";
  }
  return "?";
}

ObstacleOverrides::ObstacleOverrides(std::vector<std::string> ids, std::string world_frame)
    : ids_(std::move(ids)),
      world_frame_(std::move(world_frame)),
      poses_(ids_.size(), Eigen::Isometry3d::Identity()),
      active_(ids_.size(), false) {}

OverrideStatus ObstacleOverrides::set(const std::string& frame_id, const std::string& id,
                                      const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation) {
  OverrideStatus status = OverrideStatus::kOk;
  const auto it = std::find(ids_.begin(), ids_.end(), id);
  if (frame_id != world_frame_) {
    status = OverrideStatus::kWrongFrame;
  } else if (it == ids_.end()) {
    status = OverrideStatus::kUnknownObstacle;
  } else if (!position.allFinite() || !orientation.coeffs().allFinite()) {
    status = OverrideStatus::kNonFinitePose;
  } else if (std::abs(orientation.norm() - 1.0) > kQuaternionNormTolerance) {
    status = OverrideStatus::kNotUnitQuaternion;
  }
  if (status != OverrideStatus::kOk) {
    ++rejected_;
    return status;
  }
  const size_t i = static_cast<size_t>(it - ids_.begin());
  poses_[i] = Eigen::Isometry3d::Identity();
  poses_[i].translation() = position;
  poses_[i].linear() = orientation.normalized().toRotationMatrix();
  active_[i] = true;
  ++accepted_;
  return status;
}

}  // namespace sim
}  // namespace replan
