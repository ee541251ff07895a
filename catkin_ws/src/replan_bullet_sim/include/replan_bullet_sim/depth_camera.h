/// @file
/// A simulated depth camera: one Bullet ray test per pixel against the ground and the obstacles (the robot does not
/// see itself). Points are returned in the camera body frame (REP-103: x forward, y left, z up).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "replan_bullet_sim/simulated_world.h"
#include "replan_core/common/parameter_table.h"

namespace replan {
namespace sim {

struct DepthCameraOptions {
  int width = 64;
  int height = 48;
  double horizontal_fov = 1.0;  ///< rad
  double vertical_fov = 0.78;   ///< rad
  double min_range = 0.2;       ///< m
  double max_range = 5.0;       ///< m
  double rate_hz = 10.0;
  bool include_ground = false;  ///< floor points are usually removed before fusing into an OctoMap
  /// The ranges of parameterTable(), then width * height and min_range < max_range.
  bool validate(std::string* error) const;
  /// Name (the simulator's ~camera/<name>), range, unit and meaning of every field.
  static const ParameterTable<DepthCameraOptions>& parameterTable();
};

class DepthCamera {
 public:
  explicit DepthCamera(const DepthCameraOptions& options = DepthCameraOptions());
  /// Casts all rays from `camera_in_world` and fills `points` (camera frame). Not real-time safe (Bullet's ray
  /// callbacks); run it outside the physics step's critical path.
  void render(const SimulatedWorld& world, const Eigen::Isometry3d& camera_in_world,
              std::vector<Eigen::Vector3f>* points) const;
  const DepthCameraOptions& options() const { return options_; }

 private:
  DepthCameraOptions options_;
  std::vector<Eigen::Vector3d> directions_;  ///< unit rays in the camera frame, row-major
};

}  // namespace sim
}  // namespace replan
