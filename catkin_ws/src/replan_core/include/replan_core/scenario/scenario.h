/// @file
/// The scenario file (docs/DESIGN.md, "Scenario file"): one walking task in one world, read by the planner CLI,
/// the simulator and the tests alike.
#pragma once

#include <Eigen/Geometry>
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

  bool moves() const { return !trajectory.empty(); }
  /// Pose at time t (s): interpolates position linearly and orientation by slerp.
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
