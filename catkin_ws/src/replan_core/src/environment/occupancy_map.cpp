#include "replan_core/environment/occupancy_map.h"

#include <octomap/AbstractOcTree.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "replan_core/common/logger.h"

namespace replan {

namespace {
const Logger kLog("replan.environment");

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Interleaves the key bits as octomap's child index does: x in bit 0, y in bit 1, z in bit 2 of each level.
uint64_t morton(uint64_t packed) {
  auto spread = [](uint64_t v) {
    v &= 0xffff;
    v = (v | (v << 16)) & 0x0000ff0000ffull;
    v = (v | (v << 8)) & 0x00f00f00f00full;
    v = (v | (v << 4)) & 0x0c30c30c30c3ull;
    v = (v | (v << 2)) & 0x249249249249ull;
    return v;
  };
  return spread(packed >> 32) | (spread(packed >> 16) << 1) | (spread(packed) << 2);
}
}  // namespace

bool OccupancyMapParameters::validate(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(resolution >= 0.001 && resolution <= 1.0)) return fail("resolution must lie in [0.001, 1] m");
  if (!(max_range > 0.0 && max_range <= 100.0)) return fail("max_range must lie in (0, 100] m");
  if (max_points_per_cloud < 1) return fail("max_points_per_cloud must be >= 1");
  if (max_cells_per_obstacle < 1) return fail("max_cells_per_obstacle must be >= 1");
  if (!(std::abs(min_point_height) <= 1.0)) return fail("min_point_height must lie in [-1, 1] m");
  return true;
}

OccupancyMap::OccupancyMap(const OccupancyMapParameters& params) : params_(params) {
  std::string error;
  if (!params_.validate(&error)) {
    kLog.error("invalid occupancy map parameters (%s); using defaults", error.c_str());
    params_ = OccupancyMapParameters();
  }
  grid_.resolution = params_.resolution;
  tree_ = std::make_shared<octomap::OcTree>(params_.resolution);
  sensor_ = std::make_unique<octomap::OcTree>(params_.resolution);
  sensor_->enableChangeDetection(true);
  fcl_tree_ = std::make_shared<const fcl::OcTree<double>>(std::static_pointer_cast<const octomap::OcTree>(tree_));
}

std::vector<std::string> OccupancyMap::obstacleIds() const {
  std::vector<std::string> ids;
  for (const auto& kv : obstacles_) ids.push_back(kv.first);
  std::sort(ids.begin(), ids.end());
  return ids;
}

const std::vector<uint64_t>* OccupancyMap::obstacleCells(const std::string& id) const {
  const auto it = obstacles_.find(id);
  return it == obstacles_.end() ? nullptr : &it->second.cells;
}

bool OccupancyMap::occupiedByAnySource(uint64_t key) const {
  if (tracked_count_.count(key)) return true;
  if (static_cells_.count(key)) return true;
  if (!sensor_->getRoot()) return false;
  const octomap::OcTreeNode* n = sensor_->search(unpackKey(key));
  return n && sensor_->isNodeOccupied(n);
}

void OccupancyMap::occupy(uint64_t key) { pending_.push_back({morton(key), key, tree_->getClampingThresMaxLog()}); }

void OccupancyMap::flush() {
  if (pending_.empty()) return;
  std::stable_sort(pending_.begin(), pending_.end(),
                   [](const PendingCell& a, const PendingCell& b) { return a.morton < b.morton; });
  if (!tree_->getRoot()) tree_->setNodeValue(unpackKey(pending_.front().key), pending_.front().value, false);
  flushRecurs(tree_->getRoot(), 0, false, pending_.data(), pending_.data() + pending_.size());
  pending_.clear();
}

void OccupancyMap::flushRecurs(octomap::OcTreeNode* node, unsigned depth, bool fresh, const PendingCell* begin,
                               const PendingCell* end) {
  const unsigned tree_depth = tree_->getTreeDepth();
  if (depth == tree_depth) {
    node->setLogOdds((end - 1)->value);  // the last queued value of this cell wins
    return;
  }
  // A pruned leaf stands for all its cells: give them its value before changing some.
  if (!fresh && !tree_->nodeHasChildren(node)) tree_->expandNode(node);
  const unsigned shift = 3 * (tree_depth - 1 - depth);
  for (const PendingCell* p = begin; p != end;) {
    const unsigned idx = static_cast<unsigned>((p->morton >> shift) & 7);
    const PendingCell* q = p;
    while (q != end && ((q->morton >> shift) & 7) == idx) ++q;
    bool child_fresh = false;
    if (!tree_->nodeChildExists(node, idx)) {
      tree_->createNodeChild(node, idx);
      child_fresh = true;
    }
    flushRecurs(tree_->getNodeChild(node, idx), depth + 1, child_fresh, p, q);
    p = q;
  }
  // Eight equal leaves collapse into one (as octomap's own updates do): fewer nodes for FCL to walk.
  if (!tree_->pruneNode(node)) node->updateOccupancyChildren();  // max: occupied when a cell below is
}

void OccupancyMap::vacate(uint64_t key) {
  if (!occupiedByAnySource(key)) markFree(key);
}

void OccupancyMap::markFree(uint64_t key) {
  // Free at the clamping minimum rather than deleted: octomap 1.9's deleteNode() frees a parent that lost its last
  // child without freeing its child array. FCL skips free branches as fast as missing ones.
  pending_.push_back({morton(key), key, tree_->getClampingThresMinLog()});
}

bool OccupancyMap::fusedOccupied(const octomap::OcTreeKey& key) const {
  const octomap::OcTreeNode* n = tree_->search(key);
  return n && tree_->isNodeOccupied(n);
}

MapStatus OccupancyMap::setObstacle(const std::string& id, const ObstacleShape& shape, const ObstaclePose& pose,
                                    ObstacleUpdate* update, std::string* error) {
  if (id.empty()) {
    if (error) *error = "obstacle id is empty";
    return MapStatus::kEmptyId;
  }
  const MapStatus st = validateShape(shape, error);
  if (st != MapStatus::kOk) return st;
  return place(id, shape, pose, update, error);
}

const ObstaclePose* OccupancyMap::obstaclePose(const std::string& id) const {
  const auto it = obstacles_.find(id);
  return it == obstacles_.end() ? nullptr : &it->second.pose;
}

MapStatus OccupancyMap::moveObstacle(const std::string& id, const ObstaclePose& pose, ObstacleUpdate* update,
                                     std::string* error) {
  const auto it = obstacles_.find(id);
  if (it == obstacles_.end()) {
    if (error) *error = "no tracked obstacle '" + id + "'";
    return MapStatus::kUnknownObstacle;
  }
  return place(id, it->second.shape, pose, update, error);
}

MapStatus OccupancyMap::place(const std::string& id, const ObstacleShape& shape, const ObstaclePose& pose,
                              ObstacleUpdate* update, std::string* error) {
  ObstacleUpdate local;
  if (!update) update = &local;
  *update = ObstacleUpdate();
  MapStatus st = validatePose(pose, error);
  if (st != MapStatus::kOk) return st;
  std::vector<uint64_t> cells;
  st = rasterizeShape(shape, pose.isometry(), grid_, params_.max_cells_per_obstacle, &cells, error);
  if (st != MapStatus::kOk) return st;
  // Validation is over: from here on the update cannot fail, so the map never ends up half-changed.
  auto it = obstacles_.find(id);
  if (it == obstacles_.end()) it = obstacles_.emplace(id, Tracked()).first;
  it->second.shape = shape;
  it->second.pose = pose;
  replaceCells(&it->second.cells, std::move(cells), update);
  flush();
  ++revision_;
  return MapStatus::kOk;
}

void OccupancyMap::replaceCells(std::vector<uint64_t>* current, std::vector<uint64_t>&& next, ObstacleUpdate* update) {
  // Both sets are sorted: one merge pass finds the vacated cells (old only) and the new ones (new only).
  std::vector<uint64_t>& old_cells = *current;
  size_t i = 0, j = 0;
  scratch_.clear();  // vacated
  while (i < old_cells.size() || j < next.size()) {
    if (j == next.size() || (i < old_cells.size() && old_cells[i] < next[j])) {
      scratch_.push_back(old_cells[i++]);
    } else if (i == old_cells.size() || next[j] < old_cells[i]) {
      const uint64_t k = next[j++];
      if (tracked_count_[k]++ == 0) {
        const octomap::OcTreeNode* n = tree_->search(unpackKey(k));
        if (!n) ++update->cells_added;
        occupy(k);
      }
    } else {
      ++i;
      ++j;
    }
  }
  for (const uint64_t k : scratch_) {
    auto c = tracked_count_.find(k);
    if (--c->second == 0) tracked_count_.erase(c);
    if (occupiedByAnySource(k)) {
      ++update->cells_kept;
    } else {
      markFree(k);
      ++update->cells_cleared;
    }
  }
  old_cells = std::move(next);
}

MapStatus OccupancyMap::removeObstacle(const std::string& id, ObstacleUpdate* update) {
  ObstacleUpdate local;
  if (!update) update = &local;
  *update = ObstacleUpdate();
  const auto it = obstacles_.find(id);
  if (it == obstacles_.end()) return MapStatus::kUnknownObstacle;
  replaceCells(&it->second.cells, std::vector<uint64_t>(), update);
  flush();
  obstacles_.erase(it);
  ++revision_;
  return MapStatus::kOk;
}

MapStatus OccupancyMap::insertPointCloud(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& origin,
                                         CloudInsertion* result, std::string* error) {
  CloudInsertion local;
  if (!result) result = &local;
  *result = CloudInsertion();
  result->points_in = points.size();
  if (!origin.allFinite()) {
    if (error) *error = "sensor origin has NaN or inf values";
    return MapStatus::kNonFinitePoint;
  }
  size_t finite = 0, floor = 0;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    ++finite;
    if (p.z() < params_.min_point_height) ++floor;
  }
  result->points_rejected = points.size() - finite;
  result->points_floor = floor;
  finite -= floor;
  // Decimate evenly so that one flood of points cannot stall the planner.
  const size_t stride = std::max<size_t>(1, (finite + params_.max_points_per_cloud - 1) / params_.max_points_per_cloud);
  octomap::Pointcloud cloud;
  cloud.reserve(finite / stride + 1);
  size_t n = 0;
  for (const auto& p : points) {
    if (!p.allFinite() || p.z() < params_.min_point_height) continue;
    if (n++ % stride == 0)
      cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  }
  result->points_used = cloud.size();
  sensor_->resetChangeDetection();
  sensor_->insertPointCloud(cloud, octomap::point3d(origin.x(), origin.y(), origin.z()), params_.max_range, false,
                            true);
  for (auto it = sensor_->changedKeysBegin(); it != sensor_->changedKeysEnd(); ++it) {
    const uint64_t k = packKey(it->first);
    const bool present = fusedOccupied(it->first);
    const bool wanted = occupiedByAnySource(k);
    if (wanted && !present) {
      occupy(k);
      ++result->cells_changed;
    } else if (!wanted && present) {
      markFree(k);
      ++result->cells_changed;
    }
  }
  sensor_->resetChangeDetection();
  flush();
  if (result->cells_changed > 0) ++revision_;
  return MapStatus::kOk;
}

void OccupancyMap::clearPointClouds() {
  std::vector<uint64_t> keys;
  for (auto it = sensor_->begin_leafs(); it != sensor_->end_leafs(); ++it) {
    if (!sensor_->isNodeOccupied(*it)) continue;
    // A pruned sensor leaf covers several cells of ours.
    const int cells = static_cast<int>(std::lround(it.getSize() / params_.resolution));
    const octomap::OcTreeKey base = sensor_->coordToKey(
        it.getCoordinate() - octomap::point3d(1, 1, 1) * (0.5 * it.getSize() - 0.5 * params_.resolution));
    for (int a = 0; a < cells; ++a)
      for (int b = 0; b < cells; ++b)
        for (int c = 0; c < cells; ++c)
          keys.push_back(packKey(octomap::OcTreeKey(base[0] + a, base[1] + b, base[2] + c)));
  }
  sensor_->clear();
  for (const uint64_t k : keys) vacate(k);
  flush();
  ++revision_;
}

MapStatus OccupancyMap::loadStaticMap(const std::string& path, std::string* error) {
  if (!std::ifstream(path).good()) {
    if (error) *error = path + ": cannot open";
    return MapStatus::kFileNotFound;
  }
  std::unique_ptr<octomap::OcTree> loaded;
  if (endsWith(path, ".bt")) {
    loaded = std::make_unique<octomap::OcTree>(0.1);
    if (!loaded->readBinary(path)) loaded.reset();
  } else if (endsWith(path, ".ot")) {
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(path));
    if (auto* t = dynamic_cast<octomap::OcTree*>(any.get())) {
      any.release();
      loaded.reset(t);
    }
  } else {
    if (error) *error = path + ": expected a .bt or .ot OctoMap file";
    return MapStatus::kParseError;
  }
  if (!loaded) {
    if (error) *error = path + ": not a readable OctoMap OcTree";
    return MapStatus::kParseError;
  }
  std::unordered_set<uint64_t> cells;
  const double eps = 1e-6;
  for (auto it = loaded->begin_leafs(); it != loaded->end_leafs(); ++it) {
    if (!loaded->isNodeOccupied(*it)) continue;
    const octomap::point3d c = it.getCoordinate();
    const double h = 0.5 * it.getSize();
    int lo[3], hi[3];
    for (int d = 0; d < 3; ++d) {
      if (!grid_.toKey(c(d) - h + eps, &lo[d]) || !grid_.toKey(c(d) + h - eps, &hi[d])) {
        if (error) *error = path + ": map extends beyond the key range";
        return MapStatus::kShapeTooLarge;
      }
    }
    for (int a = lo[0]; a <= hi[0]; ++a)
      for (int b = lo[1]; b <= hi[1]; ++b)
        for (int k = lo[2]; k <= hi[2]; ++k) cells.insert(packKey(octomap::OcTreeKey(a, b, k)));
  }
  std::unordered_set<uint64_t> previous;
  previous.swap(static_cells_);
  static_cells_ = std::move(cells);
  for (const uint64_t k : previous)
    if (!static_cells_.count(k)) vacate(k);
  for (const uint64_t k : static_cells_) occupy(k);
  flush();
  ++revision_;
  kLog.info("static map %s: %zu occupied cells at %.3f m (source resolution %.3f m)", path.c_str(),
            static_cells_.size(), params_.resolution, loaded->getResolution());
  return MapStatus::kOk;
}

size_t OccupancyMap::numOccupiedCells() const {
  size_t n = 0;
  for (auto it = tree_->begin_leafs(); it != tree_->end_leafs(); ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    const size_t side = static_cast<size_t>(std::lround(it.getSize() / params_.resolution));
    n += side * side * side;
  }
  return n;
}

bool OccupancyMap::isOccupied(const Eigen::Vector3d& p) const {
  octomap::OcTreeKey key;
  if (!tree_->coordToKeyChecked(octomap::point3d(p.x(), p.y(), p.z()), key)) return false;
  return fusedOccupied(key);
}

size_t OccupancyMap::memoryUsage() const {
  size_t bytes = tree_->memoryUsage() + sensor_->memoryUsage();
  bytes += tracked_count_.size() * (sizeof(uint64_t) + sizeof(uint32_t) + 2 * sizeof(void*));
  bytes += static_cells_.size() * (sizeof(uint64_t) + 2 * sizeof(void*));
  for (const auto& kv : obstacles_) bytes += kv.second.cells.capacity() * sizeof(uint64_t);
  return bytes;
}

}  // namespace replan
