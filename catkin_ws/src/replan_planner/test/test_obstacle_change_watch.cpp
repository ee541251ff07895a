#include <gtest/gtest.h>

#include <limits>

#include "replan_planner/obstacle_change_watch.h"

namespace replan {
namespace {

replan_msgs::Obstacles3D frame(double stamp, double box_x, bool with_pillar = false) {
  replan_msgs::Obstacles3D f;
  f.header.stamp = ros::Time(stamp);
  replan_msgs::Obstacle3D box;
  box.id = "box";
  box.shape = replan_msgs::Obstacle3D::BOX;
  box.size = {0.3, 0.3, 0.6};
  box.pose.position.x = box_x;
  box.pose.orientation.w = 1.0;
  f.obstacles.push_back(box);
  if (with_pillar) {
    replan_msgs::Obstacle3D p = box;
    p.id = "pillar";
    p.pose.position.x = 5.0;
    f.obstacles.push_back(p);
  }
  return f;
}

TEST(ObstacleChangeWatch, AChangedFrameWaitsUntilTheFrameStampedAsLateIsTaken) {
  ObstacleChangeWatch w(0.5);
  EXPECT_FALSE(w.waiting(0.0));
  w.observe(frame(10.0, 1.0), 100.0);  // the first frame adds the box
  EXPECT_TRUE(w.waiting(100.0));
  w.taken(ros::Time(10.0));
  EXPECT_FALSE(w.waiting(100.0));
  // The same box again: nothing waits, whatever its stamp.
  w.observe(frame(10.01, 1.0), 100.01);
  EXPECT_FALSE(w.waiting(100.01));
  EXPECT_EQ(w.changes(), 1u);
  // It moves by 1 mm: waits while older frames are taken, not once it is.
  w.observe(frame(10.02, 1.001), 100.02);
  EXPECT_TRUE(w.waiting(100.02));
  w.taken(ros::Time(10.01));
  EXPECT_TRUE(w.waiting(100.03));
  w.taken(ros::Time(10.02));
  EXPECT_FALSE(w.waiting(100.03));
  // An obstacle added, then removed: both are changes.
  w.observe(frame(10.03, 1.001, true), 100.04);
  EXPECT_TRUE(w.waiting(100.04));
  w.taken(ros::Time(10.03));
  w.observe(frame(10.04, 1.001), 100.05);
  EXPECT_TRUE(w.waiting(100.05));
  EXPECT_EQ(w.changes(), 4u);
}

TEST(ObstacleChangeWatch, AChangedFrameNeverTakenStopsWaitingAfterTheMaximumWait) {
  // The planning thread's queue dropped it for a newer frame that changed nothing, say.
  ObstacleChangeWatch w(0.5);
  w.observe(frame(10.0, 1.0), 100.0);
  EXPECT_TRUE(w.waiting(100.4));
  EXPECT_FALSE(w.waiting(100.6));
}

TEST(ObstacleChangeWatch, UnreadableFramesAndWildStampsDoNotBlockLaterChanges) {
  ObstacleChangeWatch w(0.5);
  w.observe(frame(10.0, 1.0), 100.0);
  w.taken(ros::Time(10.0));
  // NaN compares unequal: a change. The planning thread rejects it (it takes no frame), and the next one it takes
  // ends the wait.
  w.observe(frame(10.1, std::numeric_limits<double>::quiet_NaN()), 100.1);
  EXPECT_TRUE(w.waiting(100.1));
  w.observe(frame(10.11, 1.0), 100.11);
  w.taken(ros::Time(10.11));
  EXPECT_FALSE(w.waiting(100.11));
  // A stamp far in the future, rejected: it waits at most max_wait, and the next change counts with its own stamp.
  w.observe(frame(4e9, 2.0), 100.2);
  EXPECT_TRUE(w.waiting(100.3));
  EXPECT_FALSE(w.waiting(100.8));
  w.observe(frame(10.9, 1.5), 100.9);
  EXPECT_TRUE(w.waiting(100.9));
  w.taken(ros::Time(10.9));
  EXPECT_FALSE(w.waiting(100.9));
}

}  // namespace
}  // namespace replan
