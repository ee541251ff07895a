// World updates: an obstacle frame is applied whole or not at all, and says what it changed.
#include <gtest/gtest.h>

#include <limits>

#include "replan_core/environment/world_update.h"

using namespace replan;

namespace {

constexpr double kTeleport = 1.0;  // m

ObstacleEntry box(const std::string& id, double x, double y, double yaw = 0.0) {
  return {id, ObstacleShape::box(0.3, 0.3, 0.6), ObstaclePose::fromXyzRpy(x, y, 0.3, 0, 0, yaw)};
}

void fill(const ObstacleFrame& frame, OccupancyMap* map) {
  ASSERT_EQ(applyObstacleFrame(frame, kTeleport, map).status, MapStatus::kOk);
}

}  // namespace

TEST(WorldUpdate, AGoodFrameIsAppliedAndReportsAChange) {
  OccupancyMap map;
  const ObstacleFrameResult r = applyObstacleFrame({box("crate", 1, 0), box("barrel", 2, 1)}, kTeleport, &map);
  ASSERT_EQ(r.status, MapStatus::kOk) << r.error;
  EXPECT_TRUE(r.changed);
  EXPECT_TRUE(r.teleported.empty());
  EXPECT_TRUE(map.hasObstacle("crate"));
  EXPECT_TRUE(map.hasObstacle("barrel"));
  EXPECT_TRUE(map.isOccupied(Eigen::Vector3d(1, 0, 0.3)));
}

TEST(WorldUpdate, OneBadEntryDropsTheWholeFrameAndLeavesTheMapUnchanged) {
  OccupancyMap map;
  fill({box("crate", 1, 0), box("barrel", 2, 1)}, &map);
  const uint64_t revision = map.revision();
  ObstacleEntry bad = box("barrel", 2.5, 1);
  bad.pose.position.x() = std::numeric_limits<double>::quiet_NaN();
  // The frame moves the crate and has a bad barrel: neither the move nor the barrel's removal happens.
  const ObstacleFrameResult r = applyObstacleFrame({box("crate", 1.2, 0), bad}, kTeleport, &map);
  EXPECT_EQ(r.status, MapStatus::kNonFinitePose);
  EXPECT_NE(r.error.find("barrel"), std::string::npos) << r.error;
  EXPECT_FALSE(r.changed);
  EXPECT_EQ(map.revision(), revision);
  EXPECT_TRUE(map.hasObstacle("barrel"));
  EXPECT_TRUE(map.isOccupied(Eigen::Vector3d(1, 0, 0.3)));

  ObstacleEntry flat = box("crate", 1.2, 0);
  flat.shape = ObstacleShape::box(0.3, 0.0, 0.6);
  EXPECT_EQ(applyObstacleFrame({flat}, kTeleport, &map).status, MapStatus::kDegenerateShape);
  EXPECT_EQ(applyObstacleFrame({box("", 1, 0)}, kTeleport, &map).status, MapStatus::kEmptyId);
  EXPECT_EQ(map.revision(), revision);
}

TEST(WorldUpdate, ADuplicateIdDropsTheFrame) {
  OccupancyMap map;
  fill({box("crate", 1, 0)}, &map);
  const uint64_t revision = map.revision();
  const ObstacleFrameResult r = applyObstacleFrame({box("crate", 1, 0), box("crate", 3, 0)}, kTeleport, &map);
  EXPECT_EQ(r.status, MapStatus::kDuplicateId);
  EXPECT_NE(r.error.find("crate"), std::string::npos) << r.error;
  EXPECT_EQ(map.revision(), revision);
  EXPECT_FALSE(map.isOccupied(Eigen::Vector3d(3, 0, 0.3)));
}

TEST(WorldUpdate, ObstaclesMissingFromAFrameAreRemoved) {
  OccupancyMap map;
  fill({box("crate", 1, 0), box("barrel", 2, 1)}, &map);
  const ObstacleFrameResult r = applyObstacleFrame({box("crate", 1, 0)}, kTeleport, &map);
  ASSERT_EQ(r.status, MapStatus::kOk) << r.error;
  EXPECT_TRUE(r.changed);
  EXPECT_FALSE(map.hasObstacle("barrel"));
  EXPECT_FALSE(map.isOccupied(Eigen::Vector3d(2, 1, 0.3)));
  EXPECT_TRUE(applyObstacleFrame({}, kTeleport, &map).changed);  // an empty frame: nothing is tracked any more
  EXPECT_TRUE(map.obstacleIds().empty());
}

TEST(WorldUpdate, AnUnchangedFrameReportsNoChangeAndATurnDoes) {
  OccupancyMap map;
  fill({box("crate", 1, 0)}, &map);
  const uint64_t revision = map.revision();
  const ObstacleFrameResult same = applyObstacleFrame({box("crate", 1, 0)}, kTeleport, &map);
  EXPECT_EQ(same.status, MapStatus::kOk);
  EXPECT_FALSE(same.changed);
  EXPECT_EQ(map.revision(), revision);
  const ObstacleFrameResult turned = applyObstacleFrame({box("crate", 1, 0, 0.5)}, kTeleport, &map);
  EXPECT_TRUE(turned.changed);
  EXPECT_TRUE(turned.teleported.empty());
}

TEST(WorldUpdate, AJumpOverTheTeleportDistanceIsReported) {
  OccupancyMap map;
  fill({box("crate", 1, 0), box("barrel", 2, 1)}, &map);
  const ObstacleFrameResult r = applyObstacleFrame({box("crate", 1.5, 0), box("barrel", 2, -0.6)}, kTeleport, &map);
  ASSERT_EQ(r.status, MapStatus::kOk) << r.error;
  EXPECT_TRUE(r.changed);
  ASSERT_EQ(r.teleported.size(), 1u);  // the crate moved 0.5 m, the barrel 1.6 m
  EXPECT_EQ(r.teleported[0].id, "barrel");
  EXPECT_NEAR(r.teleported[0].distance, 1.6, 1e-9);
  EXPECT_TRUE(map.isOccupied(Eigen::Vector3d(2, -0.6, 0.3)));
  EXPECT_FALSE(map.isOccupied(Eigen::Vector3d(2, 1, 0.3)));
}

TEST(WorldUpdate, FloorZonesAreReplacedWholeOrNotAtAll) {
  FloorZones zones;
  const FloorZone puddle{"puddle", {{0, 0}, {1, 0}, {1, 1}}};
  std::string error;
  ASSERT_EQ(applyFloorZones({puddle}, &zones, &error), MapStatus::kOk) << error;
  ASSERT_EQ(zones.zones().size(), 1u);
  const FloorZone sliver{"sliver", {{0, 0}, {1, 0}}};
  EXPECT_NE(applyFloorZones({FloorZone{"oil", {{2, 0}, {3, 0}, {3, 1}}}, sliver}, &zones, &error), MapStatus::kOk);
  EXPECT_NE(error.find("sliver"), std::string::npos) << error;
  ASSERT_EQ(zones.zones().size(), 1u);
  EXPECT_EQ(zones.zones()[0].id, "puddle");
  ASSERT_EQ(applyFloorZones({}, &zones, &error), MapStatus::kOk);
  EXPECT_TRUE(zones.zones().empty());
}
