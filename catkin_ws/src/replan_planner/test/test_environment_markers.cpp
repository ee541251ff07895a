#include <gtest/gtest.h>

#include "replan_core/environment/occupancy_map.h"
#include "replan_planner/environment_markers.h"

using namespace replan;

TEST(EnvironmentMarkers, OneCubeListPerDepthHoldingEveryVisibleOccupiedCell) {
  OccupancyMap map;
  ASSERT_EQ(
      map.setObstacle("box", ObstacleShape::box(0.16, 0.16, 0.16), ObstaclePose::fromXyzRpy(0.08, 0.08, 0.08, 0, 0, 0)),
      MapStatus::kOk);
  ASSERT_EQ(
      map.setObstacle("bar", ObstacleShape::box(0.01, 0.3, 0.01), ObstaclePose::fromXyzRpy(1.005, 0, 0.5, 0, 0, 0)),
      MapStatus::kOk);
  // Move the bar: its old cells are free nodes now and must not be drawn.
  ASSERT_EQ(map.moveObstacle("bar", ObstaclePose::fromXyzRpy(2.005, 0, 0.5, 0, 0, 0)), MapStatus::kOk);
  const auto markers = occupiedCellMarkers(map.octree(), "map", ros::Time(0));
  ASSERT_EQ(markers.markers.size(), map.octree().getTreeDepth() + 1u);
  double volume = 0.0;
  for (const auto& m : markers.markers) {
    EXPECT_EQ(m.type, visualization_msgs::Marker::CUBE_LIST);
    EXPECT_EQ(m.header.frame_id, "map");
    EXPECT_EQ(m.colors.size(), m.points.size());
    if (m.points.empty()) {
      EXPECT_EQ(m.action, visualization_msgs::Marker::DELETE);
      continue;
    }
    volume += m.points.size() * m.scale.x * m.scale.y * m.scale.z;
    for (const auto& p : m.points) EXPECT_GT(std::abs(p.x - 1.0), 0.05) << "no ghost of the bar at x = 1";
  }
  // The 16 cm box prunes into 8 cm leaves, all on its surface; the bar is one cell thick: every cell is drawn.
  EXPECT_NEAR(volume, map.numOccupiedCells() * 0.02 * 0.02 * 0.02, 1e-9);
  // The 16 cm box aligned on the grid prunes into coarser leaves: at least two depths are used.
  int used = 0;
  for (const auto& m : markers.markers) used += m.points.empty() ? 0 : 1;
  EXPECT_GE(used, 2);
}

TEST(EnvironmentMarkers, SweptVolumeEdgesAndCollisionCube) {
  PieceHit a;
  a.pose.translation() = Eigen::Vector3d(1, 2, 0.1);
  a.half_extents = Eigen::Vector3d(0.1, 0.05, 0.02);
  a.link = "l_foot_link";
  const auto lines = sweptVolumeMarker({a, a}, "map", ros::Time(0), "sv", 3);
  EXPECT_EQ(lines.type, visualization_msgs::Marker::LINE_LIST);
  ASSERT_EQ(lines.points.size(), 2u * 24u);  // 12 edges per box
  for (size_t i = 0; i < lines.points.size(); i += 2) {
    const double dx = lines.points[i + 1].x - lines.points[i].x, dy = lines.points[i + 1].y - lines.points[i].y,
                 dz = lines.points[i + 1].z - lines.points[i].z;
    const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
    EXPECT_TRUE(std::abs(len - 0.2) < 1e-9 || std::abs(len - 0.1) < 1e-9 || std::abs(len - 0.04) < 1e-9) << len;
  }
  const auto cube = collisionMarker(a, "map", ros::Time(0), "hit", 0);
  EXPECT_EQ(cube.type, visualization_msgs::Marker::CUBE);
  EXPECT_NEAR(cube.scale.x, 0.2, 1e-12);
  EXPECT_NEAR(cube.pose.position.y, 2.0, 1e-12);
  EXPECT_EQ(cube.text, "l_foot_link");
}

TEST(EnvironmentMarkers, SweptVolumesOfFewerStepsThanSlotsDeleteTheRest) {
  PieceHit a;
  a.half_extents = Eigen::Vector3d(0.1, 0.05, 0.02);
  const auto two = sweptVolumeMarkers({{a}, {a, a}, {a}}, 2, "map", ros::Time(0), "sv");
  ASSERT_EQ(two.markers.size(), 2u);  // the third step is beyond the slots
  EXPECT_EQ(two.markers[0].action, visualization_msgs::Marker::ADD);
  EXPECT_EQ(two.markers[1].points.size(), 2u * 24u);
  EXPECT_EQ(two.markers[1].id, 1);

  // The last step of a walk: its volume stays, the finished step's id is deleted.
  const auto one = sweptVolumeMarkers({{a}}, 2, "map", ros::Time(0), "sv");
  ASSERT_EQ(one.markers.size(), 2u);
  EXPECT_EQ(one.markers[0].action, visualization_msgs::Marker::ADD);
  EXPECT_EQ(one.markers[1].action, visualization_msgs::Marker::DELETE);
  EXPECT_EQ(one.markers[1].id, 1);
  EXPECT_EQ(one.markers[1].ns, "sv");

  const auto none = sweptVolumeMarkers({}, 2, "map", ros::Time(0), "sv");
  ASSERT_EQ(none.markers.size(), 2u);
  EXPECT_EQ(none.markers[0].action, visualization_msgs::Marker::DELETE);
  EXPECT_EQ(none.markers[1].action, visualization_msgs::Marker::DELETE);
}

TEST(EnvironmentMarkers, CellsInsideAnObstacleAreLeftOut) {
  // A 30 cm cube off the grid's 16 cm blocks: 15 cells a side, most of them inside.
  OccupancyMap map;
  ASSERT_EQ(
      map.setObstacle("crate", ObstacleShape::box(0.3, 0.3, 0.3), ObstaclePose::fromXyzRpy(0.51, 0.51, 0.51, 0, 0, 0)),
      MapStatus::kOk);
  const octomap::OcTree& tree = map.octree();
  const auto markers = occupiedCellMarkers(tree, "map", ros::Time(0));
  double drawn = 0.0;
  for (size_t d = 0; d < markers.markers.size(); ++d) {
    const auto& m = markers.markers[d];
    drawn += m.points.size() * m.scale.x * m.scale.y * m.scale.z;
    for (const auto& p : m.points) {
      // Each drawn cell touches the crate's outside (it spans 0.36 to 0.66 m on each axis).
      const double half = 0.5 * m.scale.x;
      bool outside = false;
      for (double x : {p.x, p.y, p.z}) outside = outside || x - half < 0.36 + 1e-6 || x + half > 0.66 - 1e-6;
      EXPECT_TRUE(outside) << "a cell inside the crate is drawn at " << p.x << " " << p.y << " " << p.z;
    }
  }
  const double all = map.numOccupiedCells() * 0.02 * 0.02 * 0.02;
  EXPECT_LT(drawn, 0.6 * all) << "the crate's inside is drawn";
  // Every cell of the crate's faces is drawn: each surface point lies in a drawn cell.
  for (double u = 0.37; u < 0.65; u += 0.02)
    for (double v = 0.37; v < 0.65; v += 0.02) {
      const octomap::point3d top(u, v, 0.65);
      bool covered = false;
      for (const auto& m : markers.markers)
        for (const auto& p : m.points)
          covered = covered || (std::abs(p.x - top.x()) <= 0.5 * m.scale.x + 1e-9 &&
                                std::abs(p.y - top.y()) <= 0.5 * m.scale.y + 1e-9 &&
                                std::abs(p.z - top.z()) <= 0.5 * m.scale.z + 1e-9);
      EXPECT_TRUE(covered) << "the crate's top at " << u << " " << v << " is not drawn";
    }
}
