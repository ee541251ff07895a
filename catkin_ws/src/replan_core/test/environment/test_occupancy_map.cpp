#include <fcl/narrowphase/collision.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "replan_core/environment/floor_zones.h"
#include "replan_core/environment/occupancy_map.h"

using namespace replan;

namespace {

ObstaclePose at(double x, double y, double z, double yaw = 0.0) { return ObstaclePose::fromXyzRpy(x, y, z, 0, 0, yaw); }

bool boxCollides(const OccupancyMap& map, const Eigen::Vector3d& centre, const Eigen::Vector3d& size) {
  fcl::Box<double> box(size.x(), size.y(), size.z());
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = centre;
  fcl::CollisionRequest<double> req;
  fcl::CollisionResult<double> res;
  fcl::collide(&box, tf, map.fclTree().get(), fcl::Transform3d::Identity(), req, res);
  return res.isCollision();
}

std::vector<uint64_t> occupiedKeys(const OccupancyMap& map) {
  std::vector<uint64_t> keys;
  const auto& t = map.octree();
  for (auto it = t.begin_leafs(); it != t.end_leafs(); ++it) {
    if (!t.isNodeOccupied(*it)) continue;
    // A pruned leaf stands for all the finest cells below it.
    const int side = 1 << (t.getTreeDepth() - it.getDepth());
    const octomap::OcTreeKey k = it.getIndexKey();
    for (int a = 0; a < side; ++a)
      for (int b = 0; b < side; ++b)
        for (int c = 0; c < side; ++c) keys.push_back(packKey(octomap::OcTreeKey(k[0] + a, k[1] + b, k[2] + c)));
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

}  // namespace

TEST(OccupancyMap, BoxOccupiesTheCellsItOverlaps) {
  OccupancyMap map;
  // 0.10 x 0.06 x 0.04 box aligned with the 2 cm grid: exactly 5 x 3 x 2 cells... plus the cells it touches
  // at its faces, which the conservative test keeps. Offset by half a cell so that faces lie inside cells.
  ASSERT_EQ(map.setObstacle("b", ObstacleShape::box(0.10, 0.06, 0.04), at(0.011, 0.011, 0.031)), MapStatus::kOk);
  // x: [-0.039, 0.061] covers cells -2..3 (6), y: [-0.019, 0.041] -> -1..2 (4), z: [0.011, 0.051] -> 0..2 (3).
  EXPECT_EQ(map.numOccupiedCells(), 6u * 4u * 3u);
  EXPECT_TRUE(map.isOccupied({0.011, 0.011, 0.031}));
  EXPECT_FALSE(map.isOccupied({0.011, 0.011, 0.07}));
  EXPECT_TRUE(boxCollides(map, {0.011, 0.011, 0.031}, {0.01, 0.01, 0.01}));
  EXPECT_FALSE(boxCollides(map, {0.5, 0.5, 0.5}, {0.1, 0.1, 0.1}));
}

TEST(OccupancyMap, ThinBarOccupiesCellsAlongItsLength) {
  OccupancyMap map;
  ASSERT_EQ(map.setObstacle("bar", ObstacleShape::box(0.01, 1.0, 0.01), at(0.305, 0.0, 0.105)), MapStatus::kOk);
  for (double y = -0.49; y <= 0.49; y += 0.02) EXPECT_TRUE(map.isOccupied({0.305, y, 0.105})) << y;
}

TEST(OccupancyMap, MovingObstacleClearsExactlyTheVacatedCells) {
  OccupancyMap map;
  ASSERT_EQ(map.setObstacle("box", ObstacleShape::box(0.5, 0.5, 0.5), at(1.0, 0.0, 0.25)), MapStatus::kOk);
  const std::vector<uint64_t> before = *map.obstacleCells("box");
  EXPECT_EQ(occupiedKeys(map), before);
  ObstacleUpdate up;
  ASSERT_EQ(map.moveObstacle("box", at(1.3, 0.2, 0.25, 0.4), &up), MapStatus::kOk);
  const std::vector<uint64_t> after = *map.obstacleCells("box");
  EXPECT_EQ(occupiedKeys(map), after) << "the fused map holds the new cells and nothing else: no ghosts";
  std::vector<uint64_t> vacated;
  std::set_difference(before.begin(), before.end(), after.begin(), after.end(), std::back_inserter(vacated));
  ASSERT_FALSE(vacated.empty());
  EXPECT_EQ(up.cells_cleared, vacated.size());
  EXPECT_EQ(up.cells_kept, 0u);
  // The old position is free for FCL too.
  EXPECT_FALSE(boxCollides(map, {0.8, -0.2, 0.25}, {0.05, 0.05, 0.05}));
  EXPECT_TRUE(boxCollides(map, {1.3, 0.2, 0.25}, {0.05, 0.05, 0.05}));
}

TEST(OccupancyMap, VacatedCellsThatAnotherObstacleOccupiesStay) {
  OccupancyMap map;
  ASSERT_EQ(map.setObstacle("a", ObstacleShape::box(0.4, 0.4, 0.4), at(0.0, 0.0, 0.2)), MapStatus::kOk);
  ASSERT_EQ(map.setObstacle("b", ObstacleShape::sphere(0.15), at(0.1, 0.1, 0.2)), MapStatus::kOk);
  const std::vector<uint64_t> b_cells = *map.obstacleCells("b");
  ObstacleUpdate up;
  ASSERT_EQ(map.moveObstacle("a", at(3.0, 0.0, 0.2), &up), MapStatus::kOk);
  EXPECT_GT(up.cells_kept, 0u);
  for (uint64_t k : b_cells) EXPECT_TRUE(map.octree().isNodeOccupied(map.octree().search(unpackKey(k))));
  ASSERT_EQ(map.removeObstacle("b"), MapStatus::kOk);
  EXPECT_EQ(occupiedKeys(map), *map.obstacleCells("a"));
}

TEST(OccupancyMap, BadInputIsRejectedAndTheMapIsUnchanged) {
  OccupancyMap map;
  ASSERT_EQ(map.setObstacle("box", ObstacleShape::box(0.3, 0.3, 0.3), at(1.0, 0.0, 0.15)), MapStatus::kOk);
  const std::vector<uint64_t> cells = occupiedKeys(map);
  const uint64_t rev = map.revision();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::string error;

  EXPECT_EQ(map.moveObstacle("box", at(nan, 0.0, 0.15), nullptr, &error), MapStatus::kNonFinitePose);
  EXPECT_NE(error.find("NaN"), std::string::npos);
  ObstaclePose skew = at(1.0, 0.0, 0.15);
  skew.orientation.coeffs() *= 1.2;
  EXPECT_EQ(map.moveObstacle("box", skew, nullptr, &error), MapStatus::kNonUnitQuaternion);
  ObstaclePose inf_q = at(1.0, 0.0, 0.15);
  inf_q.orientation.w() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(map.moveObstacle("box", inf_q), MapStatus::kNonFinitePose);
  EXPECT_EQ(map.setObstacle("box", ObstacleShape::box(0.3, 0.0, 0.3), at(2, 0, 0), nullptr, &error),
            MapStatus::kDegenerateShape);
  EXPECT_EQ(map.setObstacle("c", ObstacleShape::cylinder(-0.1, 0.3), at(2, 0, 0)), MapStatus::kDegenerateShape);
  EXPECT_EQ(map.setObstacle("s", ObstacleShape::sphere(nan), at(2, 0, 0)), MapStatus::kDegenerateShape);
  EXPECT_EQ(map.setObstacle("", ObstacleShape::sphere(0.1), at(2, 0, 0)), MapStatus::kEmptyId);
  EXPECT_EQ(map.setObstacle("huge", ObstacleShape::box(100, 100, 100), at(0, 0, 0)), MapStatus::kShapeTooLarge);
  EXPECT_EQ(map.setObstacle("far", ObstacleShape::box(1, 1, 1), at(1e6, 0, 0)), MapStatus::kShapeTooLarge);
  ObstacleShape flat;
  flat.type = ObstacleShape::Type::kMesh;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  flat.triangles = {{0, 1, 2}, {1, 3, 2}, {0, 2, 1}, {1, 2, 3}};
  EXPECT_EQ(map.setObstacle("flat", flat, at(0, 0, 0)), MapStatus::kDegenerateShape);
  EXPECT_EQ(map.moveObstacle("ghost", at(0, 0, 0)), MapStatus::kUnknownObstacle);

  EXPECT_EQ(occupiedKeys(map), cells);
  EXPECT_EQ(map.revision(), rev);
  EXPECT_EQ(map.obstacleIds(), std::vector<std::string>{"box"});
}

TEST(OccupancyMap, MeshObstacleIsSolid) {
  // A closed tetrahedron-free cube mesh of 0.2 m: interior cells are occupied, not only its surface.
  ObstacleShape cube;
  cube.type = ObstacleShape::Type::kMesh;
  for (int i = 0; i < 8; ++i) cube.vertices.emplace_back(i & 1 ? 0.1 : -0.1, i & 2 ? 0.1 : -0.1, i & 4 ? 0.1 : -0.1);
  cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  OccupancyMap map;
  ASSERT_EQ(map.setObstacle("cube", cube, at(0.501, 0.501, 0.501)), MapStatus::kOk);
  EXPECT_TRUE(map.isOccupied({0.501, 0.501, 0.501}));
  EXPECT_TRUE(map.isOccupied({0.45, 0.55, 0.5}));
  EXPECT_FALSE(map.isOccupied({0.501, 0.501, 0.65}));
  OccupancyMap boxed;
  ASSERT_EQ(boxed.setObstacle("cube", ObstacleShape::box(0.2, 0.2, 0.2), at(0.501, 0.501, 0.501)), MapStatus::kOk);
  EXPECT_NEAR(static_cast<double>(map.numOccupiedCells()), static_cast<double>(boxed.numOccupiedCells()),
              0.25 * boxed.numOccupiedCells());
}

TEST(OccupancyMap, PointCloudRaysClearSensorCellsButNotTrackedObstacles) {
  OccupancyMap map;
  ASSERT_EQ(map.setObstacle("pillar", ObstacleShape::box(0.1, 0.1, 1.0), at(1.0, 0.5, 0.5)), MapStatus::kOk);
  std::vector<Eigen::Vector3d> wall;
  for (double y = -0.2; y <= 0.2; y += 0.02) wall.emplace_back(2.0, y, 0.5);
  CloudInsertion ins;
  ASSERT_EQ(map.insertPointCloud(wall, {0.0, 0.0, 0.5}, &ins), MapStatus::kOk);
  EXPECT_TRUE(map.isOccupied({2.0, 0.0, 0.5}));
  EXPECT_EQ(ins.points_used, wall.size());
  // The wall went away: rays now end behind it and clear its cells, several times to beat the hit log-odds.
  std::vector<Eigen::Vector3d> far;
  for (double y = -0.2; y <= 0.2; y += 0.02) far.emplace_back(3.0, y, 0.5);
  // Rays through the tracked pillar must not clear it.
  far.emplace_back(2.0, 1.0, 0.5);
  for (int i = 0; i < 5; ++i) ASSERT_EQ(map.insertPointCloud(far, {0.0, 0.0, 0.5}), MapStatus::kOk);
  EXPECT_FALSE(map.isOccupied({2.0, 0.0, 0.5}));
  EXPECT_TRUE(map.isOccupied({3.0, 0.0, 0.5}));
  EXPECT_TRUE(map.isOccupied({1.0, 0.5, 0.5}));
  map.clearPointClouds();
  EXPECT_FALSE(map.isOccupied({3.0, 0.0, 0.5}));
  EXPECT_TRUE(map.isOccupied({1.0, 0.5, 0.5}));
}

TEST(OccupancyMap, PointCloudInputIsBoundedAndValidated) {
  OccupancyMapParameters p;
  p.max_points_per_cloud = 100;
  OccupancyMap map(p);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 1000; ++i) pts.emplace_back(1.0, -0.5 + 0.001 * i, 0.3);
  pts.emplace_back(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  pts.emplace_back(1.0, 0.0, 0.005);  // the floor
  CloudInsertion ins;
  ASSERT_EQ(map.insertPointCloud(pts, {0, 0, 0.3}, &ins), MapStatus::kOk);
  EXPECT_EQ(ins.points_rejected, 1u);
  EXPECT_EQ(ins.points_floor, 1u);
  EXPECT_FALSE(map.isOccupied({1.0, 0.0, 0.005}));
  EXPECT_LE(ins.points_used, 100u);
  EXPECT_GE(ins.points_used, 50u);
  const uint64_t rev = map.revision();
  EXPECT_EQ(map.insertPointCloud(pts, {std::numeric_limits<double>::infinity(), 0, 0}), MapStatus::kNonFinitePoint);
  EXPECT_EQ(map.revision(), rev);
}

TEST(OccupancyMap, StaticMapIsResampledOntoTheGrid) {
  octomap::OcTree coarse(0.04);
  for (double x = 0.02; x < 0.2; x += 0.04)
    for (double y = 0.02; y < 0.2; y += 0.04) coarse.updateNode(octomap::point3d(x, y, 0.02f), true);
  const std::string path = ::testing::TempDir() + "/replan_static_map.bt";
  ASSERT_TRUE(coarse.writeBinary(path));
  OccupancyMap map;
  ASSERT_EQ(map.loadStaticMap(path), MapStatus::kOk);
  EXPECT_EQ(map.numStaticCells(), 5u * 5u * 8u);  // 25 coarse cells of 2x2x2 fine cells
  EXPECT_TRUE(map.isOccupied({0.01, 0.01, 0.01}));
  EXPECT_FALSE(map.isOccupied({0.01, 0.01, 0.05}));
  // A tracked obstacle passing through the static map does not clear it when it leaves.
  ASSERT_EQ(map.setObstacle("cart", ObstacleShape::box(0.1, 0.1, 0.1), at(0.05, 0.05, 0.05)), MapStatus::kOk);
  ASSERT_EQ(map.moveObstacle("cart", at(2.0, 0.0, 0.05)), MapStatus::kOk);
  EXPECT_TRUE(map.isOccupied({0.01, 0.01, 0.01}));
  EXPECT_FALSE(map.isOccupied({0.05, 0.05, 0.07}));
  std::string error;
  EXPECT_EQ(map.loadStaticMap("/nonexistent/map.bt", &error), MapStatus::kFileNotFound);
  std::remove(path.c_str());
}

TEST(FloorZones, SoleTouchAndValidation) {
  FloorZones zones;
  ASSERT_EQ(zones.setZone({"wet", {{2.2, -0.6}, {2.6, -0.6}, {2.6, 0.6}, {2.2, 0.6}}}), MapStatus::kOk);
  EXPECT_TRUE(zones.soleTouches({2.4, 0.0, 0.0}, 0.24, 0.14));
  EXPECT_TRUE(zones.soleTouches({2.1, 0.0, 0.0}, 0.24, 0.14));     // toe inside
  EXPECT_FALSE(zones.soleTouches({2.0, 0.0, 0.0}, 0.24, 0.14));    // toe 2 cm short
  EXPECT_TRUE(zones.soleTouches({2.0, 0.0, M_PI / 2}, 0.5, 0.6));  // a big rotated sole contains a vertex? no: edge
  EXPECT_EQ(zones.setZone({"line", {{0, 0}, {1, 1}, {2, 2}}}), MapStatus::kDegenerateShape);
  EXPECT_EQ(zones.setZone({"nan", {{0, 0}, {1, NAN}, {2, 0}}}), MapStatus::kNonFinitePose);
  EXPECT_EQ(zones.zones().size(), 1u);
}
