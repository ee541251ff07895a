// Bad input where it enters the planner node: every conversion rejects it with a reason.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "replan_planner/planner_conversions.h"

using namespace replan;

namespace {

replan_msgs::Goal goal(double x, double y, double yaw) {
  replan_msgs::Goal g;
  g.header.frame_id = "map";
  g.x = x;
  g.y = y;
  g.yaw = yaw;
  return g;
}

}  // namespace

TEST(PlannerConversions, NonFiniteAndTiltedGoalsAreRejected) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  Pose2D g;
  std::string why;
  EXPECT_TRUE(goalFromMsg(goal(1.0, 0.5, 0.2), &g, &why)) << why;
  EXPECT_NEAR(g.x, 1.0, 1e-12);
  for (const auto& bad : {goal(nan, 0, 0), goal(0, inf, 0), goal(0, 0, -inf)}) {
    why.clear();
    EXPECT_FALSE(goalFromMsg(bad, &g, &why));
    EXPECT_FALSE(why.empty());
  }
  // A 2D Nav Goal with a non-unit quaternion or one that tilts the robot.
  geometry_msgs::Pose p;
  p.orientation.w = 2.0;
  why.clear();
  EXPECT_FALSE(goalFromPoseMsg(p, &g, &why));
  p.orientation.w = std::cos(0.25);
  p.orientation.x = std::sin(0.25);  // 0.5 rad about x
  why.clear();
  EXPECT_FALSE(goalFromPoseMsg(p, &g, &why));
  EXPECT_FALSE(why.empty());
}

TEST(PlannerConversions, MalformedPointCloudsAreRejected) {
  sensor_msgs::PointCloud2 c;
  c.header.frame_id = "map";
  c.height = 1;
  c.width = 10;
  c.point_step = 12;
  c.row_step = 120;
  std::vector<Eigen::Vector3d> points;
  std::string why;
  EXPECT_FALSE(pointsFromCloud(c, &points, &why));  // no x y z fields, no data
  EXPECT_FALSE(why.empty());
  for (int i = 0; i < 3; ++i) {
    sensor_msgs::PointField f;
    f.name = std::string(1, "xyz"[i]);
    f.offset = 4 * i;
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    c.fields.push_back(f);
  }
  c.data.assign(60, 0);  // half the points the header announces
  why.clear();
  EXPECT_FALSE(pointsFromCloud(c, &points, &why));
  EXPECT_FALSE(why.empty());
  c.data.assign(120, 0);
  EXPECT_TRUE(pointsFromCloud(c, &points, &why)) << why;
  EXPECT_EQ(points.size(), 10u);
}
