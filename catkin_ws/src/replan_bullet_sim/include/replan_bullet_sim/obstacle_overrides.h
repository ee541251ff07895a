/// @file
/// Poses of the simulator's obstacles set from outside (rviz interactive markers, a replayed bag). Each override
/// is validated where it enters and then holds its obstacle at that pose, in place of the scenario's script,
/// until the next override of the same obstacle. ROS-free.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace replan {
namespace sim {

enum class OverrideStatus { kOk, kWrongFrame, kUnknownObstacle, kNonFinitePose, kNotUnitQuaternion };
const char* toString(OverrideStatus s);

class ObstacleOverrides {
 public:
  /// `ids`: the simulator's obstacles, by index; `world_frame`: the only frame overrides may be given in.
  explicit ObstacleOverrides(std::vector<std::string> ids, std::string world_frame = "map");

  /// Validates an override of obstacle `id` (the world frame, a known id, a finite position, a quaternion of norm 1
  /// within kQuaternionNormTolerance) and stores it, normalized; a rejected override changes nothing and is counted.
  OverrideStatus set(const std::string& frame_id, const std::string& id, const Eigen::Vector3d& position,
                     const Eigen::Quaterniond& orientation);
  /// The pose obstacle `i` is held at, or nullptr when nothing overrides it. Real-time safe.
  const Eigen::Isometry3d* pose(int i) const { return active_[static_cast<size_t>(i)] ? &poses_[i] : nullptr; }

  uint64_t accepted() const { return accepted_; }
  uint64_t rejected() const { return rejected_; }

 private:
  std::vector<std::string> ids_;
  std::string world_frame_;
  std::vector<Eigen::Isometry3d> poses_;
  std::vector<bool> active_;
  uint64_t accepted_ = 0;
  uint64_t rejected_ = 0;
};

}  // namespace sim
}  // namespace replan
