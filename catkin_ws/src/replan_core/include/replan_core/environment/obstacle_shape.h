/// @file
/// Tracked rigid obstacles: their shape, their pose as it arrives from motion capture, and the checks
/// every obstacle passes before it touches the map.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace replan {

/// Why an environment update was accepted or rejected. A rejected update leaves the map unchanged.
enum class MapStatus {
  kOk,
  kNonFinitePose,      ///< NaN or inf in a position or quaternion
  kNonUnitQuaternion,  ///< |q| differs from 1 by more than the tolerance
  kDegenerateShape,    ///< a size <= 0, non-finite, or a mesh without volume
  kShapeTooLarge,      ///< more cells than the per-obstacle limit, or outside the map's key range
  kUnknownObstacle,    ///< removing an id that is not tracked
  kEmptyId,
  kNonFinitePoint,  ///< a point cloud's sensor origin is not finite
  kFileNotFound,
  kParseError,
  kBadParameters,
  kDuplicateId,  ///< one id twice in a frame that lists every obstacle once
};
const char* toString(MapStatus s);

/// A rigid obstacle's geometry in its own frame; the frame is at the shape's centre (as in the scenario file).
struct ObstacleShape {
  enum class Type { kBox, kCylinder, kSphere, kMesh };
  Type type = Type::kBox;
  /// kBox: full extents x y z; kCylinder: (radius, height, 0), axis along local z; kSphere: (radius, 0, 0).
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  /// kMesh only: a closed triangle mesh, vertices in the obstacle frame (already scaled).
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;

  static ObstacleShape box(double x, double y, double z);
  static ObstacleShape cylinder(double radius, double height);
  static ObstacleShape sphere(double radius);
  /// Half extents of the shape's bounding box in its own frame.
  Eigen::Vector3d localHalfExtents() const;
};
const char* toString(ObstacleShape::Type t);

/// A pose as it arrives: the quaternion is kept raw so that a non-unit one can be rejected.
struct ObstaclePose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  ObstaclePose() = default;
  ObstaclePose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) : position(p), orientation(q) {}
  /// From the scenario file's x y z roll pitch yaw.
  static ObstaclePose fromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw);
  Eigen::Isometry3d isometry() const;  ///< orientation normalized
};

/// Tolerance on |q| - 1 for obstacle and sensor poses.
constexpr double kQuaternionNormTolerance = 1e-3;

/// Checks a pose: finite values and a unit quaternion. `error` says what is wrong.
MapStatus validatePose(const ObstaclePose& pose, std::string* error);
/// Checks a shape: finite positive sizes; a mesh with valid indices and non-zero volume.
MapStatus validateShape(const ObstacleShape& shape, std::string* error);

/// Loads a triangle mesh (STL, OBJ, DAE, ... through assimp), scaled, as a kMesh shape.
MapStatus loadMeshShape(const std::string& path, double scale, ObstacleShape* shape, std::string* error);

}  // namespace replan
