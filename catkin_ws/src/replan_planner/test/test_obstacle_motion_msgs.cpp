// The obstacle motion messages and their rviz markers: a crate crossing gets an arrow along its velocity; a swinging
// bar, once oscillating, a box over the range of its centre instead, the one the planner checks it in.
#include <gtest/gtest.h>

#include <cmath>

#include "replan_planner/obstacle_motion_msgs.h"

using namespace replan;

namespace {

ObstaclePose at(const Eigen::Vector3d& p) {
  ObstaclePose pose;
  pose.position = p;
  return pose;
}

// 4 s of 100 Hz poses: a crate crossing along x at 1 m/s, a bar's centre swinging ±0.5 m along y (2 s period).
ObstacleMotionEstimator estimatorAfterFourSeconds() {
  ObstacleMotionEstimator est;
  for (int i = 0; i <= 400; ++i) {
    const double t = 0.01 * i;
    est.update("crate", t, at(Eigen::Vector3d(t, 1.0, 0.3)));
    est.update("bar", t, at(Eigen::Vector3d(2.0, 0.5 * std::sin(M_PI * t), 1.6)));
  }
  return est;
}

const replan_msgs::ObstacleMotion* find(const replan_msgs::ObstacleMotions& msg, const std::string& id) {
  for (const auto& o : msg.obstacles)
    if (o.id == id) return &o;
  return nullptr;
}

}  // namespace

TEST(ObstacleMotionMsgs, AnOscillatingObstacleCarriesItsEnvelope) {
  replan_msgs::ObstacleMotions msg;
  obstacleMotionsToMsg(estimatorAfterFourSeconds(), 4.0, "map", ros::Time(4.0), &msg);
  const replan_msgs::ObstacleMotion* bar = find(msg, "bar");
  const replan_msgs::ObstacleMotion* crate = find(msg, "crate");
  ASSERT_TRUE(bar && crate);
  EXPECT_TRUE(bar->oscillating);
  EXPECT_FALSE(bar->still);
  EXPECT_NEAR(bar->envelope_center.y, 0.0, 0.01);
  // At least the true ±0.5 m (the filtered positions overshoot a little at the swing's ends), not much more.
  EXPECT_GE(bar->envelope_half.y, 0.5);
  EXPECT_LT(bar->envelope_half.y, 0.55);
  EXPECT_NEAR(bar->envelope_half.x, 0.0, 0.01);
  EXPECT_FALSE(crate->oscillating);
  EXPECT_NEAR(crate->twist.linear.x, 1.0, 0.02);
  EXPECT_EQ(crate->envelope_half.y, 0.0);
}

TEST(ObstacleMotionMsgs, MarkersAreAnArrowForTheCrateAndABoxForTheBar) {
  replan_msgs::ObstacleMotions msg;
  obstacleMotionsToMsg(estimatorAfterFourSeconds(), 4.0, "map", ros::Time(4.0), &msg);
  visualization_msgs::MarkerArray markers;
  obstacleMotionMarkers(msg, &markers);
  ASSERT_EQ(markers.markers.size(), 3u);  // DELETEALL, then one per obstacle
  EXPECT_EQ(markers.markers[0].action, visualization_msgs::Marker::DELETEALL);
  int arrows = 0, boxes = 0;
  for (size_t i = 1; i < markers.markers.size(); ++i) {
    const visualization_msgs::Marker& m = markers.markers[i];
    EXPECT_EQ(m.header.frame_id, "map");
    if (m.type == visualization_msgs::Marker::ARROW) {
      ++arrows;
      ASSERT_EQ(m.points.size(), 2u);
      EXPECT_NEAR(m.points[1].x - m.points[0].x, 1.0, 0.02);  // one second of its velocity
    } else if (m.type == visualization_msgs::Marker::CUBE) {
      ++boxes;
      EXPECT_EQ(m.ns, "obstacle_envelope");
      EXPECT_NEAR(m.scale.y, 2.0 * find(msg, "bar")->envelope_half.y, 1e-9);  // the centre's whole range
      EXPECT_NEAR(m.scale.x, 0.02, 1e-9);  // at least 2 cm thick where it does not move
      EXPECT_NEAR(m.pose.position.x, 2.0, 0.01);
      EXPECT_LT(m.color.a, 0.5);  // translucent: the bar shows through
    }
  }
  EXPECT_EQ(arrows, 1);
  EXPECT_EQ(boxes, 1);
}
