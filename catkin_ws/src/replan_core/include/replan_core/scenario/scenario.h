/// @file
/// The scenario file (docs/DESIGN.md, "Scenario file"): one walking task in one world, read by the planner CLI,
/// the simulator and the tests alike.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "replan_core/common/pose2d.h"

namespace replan {

/// A 3D pose as written in scenario files: position and roll-pitch-yaw (rad, applied as Rz·Ry·Rx).
struct ScenarioPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  Eigen::Isometry3d toIsometry() const;
};

struct ObstacleWaypoint {
  double t = 0.0;  ///< s since the start signal
  ScenarioPose pose;
};

/// A pendulum's swing (scenario key `swing`): the obstacle turns about a horizontal axis through `pivot` by the angle
/// amplitude · e^(−(t − start) / damping) · sin(2π (t − start) / period + phase) from its `pose`, which is its rest
/// pose (hanging straight down from the pivot, say). Before `start` it holds the pose it has at `start`.
struct ObstacleSwing {
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();  ///< m, map frame
  double axis_yaw = 0.0;   ///< rad: heading of the axis in the floor plane (0: along x, the obstacle swings across y)
  double amplitude = 0.0;  ///< rad, the largest angle from the rest pose, in (0, π/2]
  double period = 2.0;     ///< s, of a whole swing there and back
  double phase = 0.0;      ///< rad
  double start = 0.0;      ///< s since the start signal
  double damping = 0.0;    ///< s, time constant of the amplitude's decay; 0: undamped
  /// The angle at time t (s since the start signal), rad.
  double angleAt(double t) const;
  /// `rest` turned by `angle` (rad) about the axis.
  Eigen::Isometry3d turned(const Eigen::Isometry3d& rest, double angle) const;
};

struct ScenarioObstacle {
  enum class Shape { kBox, kCylinder, kSphere, kMesh };
  std::string id;
  Shape shape = Shape::kBox;
  /// kBox: x y z extents; kCylinder: radius, height; kSphere: radius; kMesh: empty.
  std::vector<double> size;
  std::string mesh_file;  ///< kMesh: absolute path (resolved against the scenario file's folder)
  double scale = 1.0;     ///< kMesh
  ScenarioPose pose;      ///< the pose at t = 0 (centre of the shape)
  /// Optional scripted motion: linear between waypoints, `pose` acting as the waypoint at t = 0, held after the last.
  std::vector<ObstacleWaypoint> trajectory;
  /// Optional swing instead (never both): `pose` is its rest pose.
  std::optional<ObstacleSwing> swing;

  bool moves() const { return !trajectory.empty() || swing.has_value(); }
  /// Pose at time t (s): interpolates position linearly and orientation by slerp, or swings.
  Eigen::Isometry3d poseAt(double t) const;
};

struct FloorZoneSpec {
  std::string id;
  std::vector<Eigen::Vector2d> polygon;  ///< map frame, at least 3 vertices, non-zero area
};

struct GoalChange {
  double t = 0.0;
  Pose2D goal;
};

/// Which sensors feed the map. Optional, defaults shown (docs/DESIGN.md, "Scenario file").
struct ScenarioSensors {
  bool motion_capture = true;  ///< tracked obstacles' poses and shapes reach the planner
  bool depth_camera = false;   ///< the head camera's point cloud reaches the planner
};

struct Scenario {
  std::string name;
  std::string robot = "hrp2c";  ///< a model in replan_description or a path to a robot config YAML
  std::string source_path;      ///< the file this was read from
  Pose2D start;
  Pose2D goal;
  double goal_tolerance_xy = 0.10;
  double goal_tolerance_yaw = 0.15;
  double time_limit = 120.0;
  std::vector<ScenarioObstacle> obstacles;
  std::vector<FloorZoneSpec> floor_zones;
  std::vector<GoalChange> goal_changes;
  ScenarioSensors sensors;

  /// The goal in force at time t (the initial goal, or the latest goal change at or before t).
  Pose2D goalAt(double t) const;
};

enum class ScenarioStatus { kOk, kFileNotFound, kParseError, kInvalid };
const char* toString(ScenarioStatus s);

/// Reads and validates a scenario. Unknown keys and bad values (non-finite numbers, wrong sizes, missing meshes,
/// non-increasing times, duplicate ids) are errors whose message names the file, the line and the key; on error
/// `scenario` is left unchanged.
ScenarioStatus loadScenario(const std::string& path, Scenario* scenario, std::string* error);

}  // namespace replan
