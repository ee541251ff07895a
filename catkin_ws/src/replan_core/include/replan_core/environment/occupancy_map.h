/// @file
/// The planner's 3D occupancy map: an octomap::OcTree fused from tracked rigid obstacles, point clouds and
/// a static map, shared with FCL as an fcl::OcTree for the swept-volume checks.
///
/// Every source keeps its own cells. In the fused tree a cell is occupied (clamping maximum) exactly when at
/// least one source occupies it; cells that were occupied once and no longer are free (clamping minimum);
/// there are no uncertain nodes, so a collision query only walks occupied branches. When a tracked obstacle moves, the
/// cells it vacated and no other source occupies are deleted in the same call — no ghost voxels. Not thread-safe:
/// update and query from one thread, or lock around both.
#pragma once

#include <fcl/geometry/octree/octree.h>
#include <octomap/OcTree.h>

#include <memory>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "replan_core/environment/obstacle_shape.h"
#include "replan_core/environment/shape_rasterizer.h"

namespace replan {

struct OccupancyMapParameters {
  double resolution = 0.02;             ///< m, cell size
  double max_range = 6.0;               ///< m, point-cloud rays are cut here (bounds the insertion time)
  size_t max_points_per_cloud = 20000;  ///< larger clouds are decimated evenly (bounds the insertion time)
  /// m; cloud points below this height are the floor, not obstacles: the soles stand there (floor at z = 0)
  double min_point_height = 0.02;
  size_t max_cells_per_obstacle = 2000000;  ///< a tracked obstacle occupying more is rejected
  bool validate(std::string* error) const;
};

/// What one point-cloud insertion did.
struct CloudInsertion {
  size_t points_in = 0;
  size_t points_used = 0;      ///< after dropping non-finite points and decimation
  size_t points_rejected = 0;  ///< non-finite
  size_t points_floor = 0;     ///< below min_point_height
  size_t cells_changed = 0;    ///< fused-map cells added or deleted
};

/// What one obstacle update did to the fused map.
struct ObstacleUpdate {
  size_t cells_added = 0;    ///< newly occupied in the fused map
  size_t cells_cleared = 0;  ///< vacated and deleted from the fused map
  size_t cells_kept = 0;     ///< vacated but still occupied by another source
};

class OccupancyMap {
 public:
  explicit OccupancyMap(const OccupancyMapParameters& params = OccupancyMapParameters());

  const OccupancyMapParameters& parameters() const { return params_; }
  double resolution() const { return params_.resolution; }

  /// Inserts a tracked obstacle, or replaces the shape and pose of the one with this id. On any rejection
  /// (empty id, NaN pose, non-unit quaternion, degenerate or oversized shape) the map is unchanged.
  MapStatus setObstacle(const std::string& id, const ObstacleShape& shape, const ObstaclePose& pose,
                        ObstacleUpdate* update = nullptr, std::string* error = nullptr);
  /// Moves a tracked obstacle, keeping its shape.
  MapStatus moveObstacle(const std::string& id, const ObstaclePose& pose, ObstacleUpdate* update = nullptr,
                         std::string* error = nullptr);
  MapStatus removeObstacle(const std::string& id, ObstacleUpdate* update = nullptr);
  bool hasObstacle(const std::string& id) const { return obstacles_.count(id) > 0; }
  /// The pose a tracked obstacle was last placed at; nullptr if unknown.
  const ObstaclePose* obstaclePose(const std::string& id) const;
  std::vector<std::string> obstacleIds() const;
  /// Sorted packed keys (packKey) of the cells an obstacle occupies; nullptr if unknown.
  const std::vector<uint64_t>* obstacleCells(const std::string& id) const;

  /// Integrates a point cloud (world frame) seen from `sensor_origin`: rays clear the cells they cross and
  /// occupy their end cells, up to max_range. Non-finite points are dropped and counted.
  MapStatus insertPointCloud(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& sensor_origin,
                             CloudInsertion* result = nullptr, std::string* error = nullptr);
  /// Forgets everything the point clouds put in the map.
  void clearPointClouds();

  /// Loads a static map from an OctoMap .bt (binary) or .ot file, replacing the previous static map. Its
  /// occupied leaves are resampled onto this map's grid (any resolution). Unchanged on failure.
  MapStatus loadStaticMap(const std::string& path, std::string* error = nullptr);
  size_t numStaticCells() const { return static_cells_.size(); }

  /// Occupied cells of the fused map (leaves at the finest depth; a pruned leaf counts its cells).
  size_t numOccupiedCells() const;
  bool isOccupied(const Eigen::Vector3d& p) const;
  /// Incremented by every change of the fused map, for the planner's revalidation.
  uint64_t revision() const { return revision_; }

  /// The fused map: nodes are occupied or free (iterate with isNodeOccupied()).
  const octomap::OcTree& octree() const { return *tree_; }
  /// The same tree as FCL geometry (shares the octree; reflects every later update).
  const std::shared_ptr<const fcl::OcTree<double>>& fclTree() const { return fcl_tree_; }
  /// Bytes used by the fused tree and the per-source cell sets.
  size_t memoryUsage() const;

 private:
  struct Tracked {
    ObstacleShape shape;
    ObstaclePose pose;
    std::vector<uint64_t> cells;  ///< sorted
  };
  MapStatus place(const std::string& id, const ObstacleShape& shape, const ObstaclePose& pose, ObstacleUpdate* update,
                  std::string* error);
  void replaceCells(std::vector<uint64_t>* current, std::vector<uint64_t>&& next, ObstacleUpdate* update);
  bool occupiedByAnySource(uint64_t key) const;
  void occupy(uint64_t key);
  void vacate(uint64_t key);
  void markFree(uint64_t key);
  /// Applies the queued cell values in one pass over the tree (Morton order), updating each inner node once.
  void flush();
  struct PendingCell {
    uint64_t morton;
    uint64_t key;
    float value;
  };
  void flushRecurs(octomap::OcTreeNode* node, unsigned depth, bool fresh, const PendingCell* begin,
                   const PendingCell* end);
  bool fusedOccupied(const octomap::OcTreeKey& key) const;

  OccupancyMapParameters params_;
  GridSpec grid_;
  std::shared_ptr<octomap::OcTree> tree_;  ///< fused
  std::shared_ptr<const fcl::OcTree<double>> fcl_tree_;
  std::unique_ptr<octomap::OcTree> sensor_;  ///< log-odds from point clouds
  std::unordered_map<std::string, Tracked> obstacles_;
  std::unordered_map<uint64_t, uint32_t> tracked_count_;  ///< how many tracked obstacles occupy each cell
  std::unordered_set<uint64_t> static_cells_;
  uint64_t revision_ = 0;
  std::vector<uint64_t> scratch_;
  std::vector<PendingCell> pending_;
};

}  // namespace replan
