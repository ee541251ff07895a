// Obstacles where they enter a node: non-finite poses and non-unit quaternions are rejected with a reason.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "replan_ros/obstacle_conversions.h"

using namespace replan;

namespace {

replan_msgs::Obstacle3D box(double x, double y, double z) {
  replan_msgs::Obstacle3D o;
  o.id = "crate";
  o.shape = replan_msgs::Obstacle3D::BOX;
  o.size = {0.3, 0.3, 0.6};
  o.pose.position.x = x;
  o.pose.position.y = y;
  o.pose.position.z = z;
  o.pose.orientation.w = 1.0;
  return o;
}

}  // namespace

TEST(ObstacleConversions, NonFinitePosesAndBadSizesAreRejected) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  std::string why;
  ObstacleShape shape;
  ObstaclePose pose;
  EXPECT_TRUE(obstacleFromMsg(box(1, 1, 0.3), &shape, &pose, &why)) << why;
  for (double v : {nan, inf}) {
    why.clear();
    EXPECT_FALSE(obstacleFromMsg(box(v, 1, 0.3), &shape, &pose, &why));
    EXPECT_FALSE(why.empty());
  }
  replan_msgs::Obstacle3D tilted = box(1, 1, 0.3);
  tilted.pose.orientation.w = 0.5;  // norm 0.5: not a rotation
  why.clear();
  EXPECT_FALSE(obstacleFromMsg(tilted, &shape, &pose, &why));
  EXPECT_FALSE(why.empty());
  replan_msgs::Obstacle3D short_size = box(1, 1, 0.3);
  short_size.size = {0.3, 0.3};
  why.clear();
  EXPECT_FALSE(obstacleFromMsg(short_size, &shape, &pose, &why));
  EXPECT_NE(why.find("crate"), std::string::npos) << why;
}

TEST(ObstacleConversions, FloorZonesWithNonFiniteVerticesAreRejected) {
  replan_msgs::FloorZones msg;
  msg.zones.resize(1);
  msg.zones[0].id = "puddle";
  geometry_msgs::Point32 p;
  for (double x : {0.0, 1.0, 1.0}) {
    p.x = x;
    p.y = x * x;
    msg.zones[0].polygon.points.push_back(p);
  }
  std::vector<FloorZone> zones;
  std::string why;
  ASSERT_TRUE(floorZonesFromMsg(msg, &zones, &why)) << why;
  ASSERT_EQ(zones.size(), 1u);
  EXPECT_EQ(zones[0].polygon.size(), 3u);
  msg.zones[0].polygon.points[1].y = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(floorZonesFromMsg(msg, &zones, &why));
  EXPECT_NE(why.find("puddle"), std::string::npos) << why;
}
