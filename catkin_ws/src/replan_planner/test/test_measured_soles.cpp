// The measured stance from tf: the simulator's tree (map -> odom -> base_link -> soles), stale and missing
// transforms, feet that do not stand on the floor.
#include <gtest/gtest.h>

#include <cmath>

#include "replan_planner/measured_soles.h"
#include "transform_message.h"

using namespace replan;

namespace {

using replan::testing::transform;

const std::string kSoles[2] = {"l_sole", "r_sole"};

// The robot stands at (2, 1) facing 0.3 rad: its waist 0.7 m up, the soles 0.095 m to each side of it, from t = 20 s
// (the base from the simulator, the soles from robot_state_publisher at their own stamps).
struct Tree {
  tf2::BufferCore tf{ros::Duration(10.0)};
  explicit Tree(double sole_z = -0.7) {
    EXPECT_TRUE(tf.setTransform(transform("map", "odom", 0.0, 0.0, 0.0, 0.0, 0.0), "test", true));
    EXPECT_TRUE(tf.setTransform(transform("odom", "base_link", 20.0, 2.0, 1.0, 0.7, 0.3), "test"));
    EXPECT_TRUE(tf.setTransform(transform("odom", "base_link", 20.2, 2.0, 1.0, 0.7, 0.3), "test"));
    for (double t : {20.0, 20.19}) {
      EXPECT_TRUE(tf.setTransform(transform("base_link", "l_sole", t, 0.0, 0.095, sole_z, 0.0), "test"));
      EXPECT_TRUE(tf.setTransform(transform("base_link", "r_sole", t, 0.0, -0.095, -0.7, 0.0), "test"));
    }
  }
};

}  // namespace

TEST(MeasuredSoles, TheSolesOnTheFloorGiveTheStanceWhereTheRobotStands) {
  Tree tree;
  Footstep l, r;
  std::string why;
  ASSERT_EQ(
      measuredStanceFromTf(tree.tf, "map", kSoles, ros::Time(20.3), 0.5, MeasuredStanceParameters(), &l, &r, &why),
      SoleLookupStatus::kOk)
      << why;
  EXPECT_NEAR(l.pose.x, 2.0 - 0.095 * std::sin(0.3), 1e-9);
  EXPECT_NEAR(l.pose.y, 1.0 + 0.095 * std::cos(0.3), 1e-9);
  EXPECT_NEAR(r.pose.y, 1.0 - 0.095 * std::cos(0.3), 1e-9);
  EXPECT_NEAR(l.pose.yaw, 0.3, 1e-9);
  EXPECT_NEAR(r.pose.yaw, 0.3, 1e-9);
}

TEST(MeasuredSoles, StaleMissingOrNotStandingIsRefusedWithAReason) {
  Tree tree;
  Footstep l, r;
  l.pose = Pose2D(7, 7, 0);
  std::string why;
  const MeasuredStanceParameters p;
  // The chain's latest common time is 20.19 s: 1.01 s before 21.2 s.
  EXPECT_EQ(measuredStanceFromTf(tree.tf, "map", kSoles, ros::Time(21.2), 0.5, p, &l, &r, &why),
            SoleLookupStatus::kStale);
  EXPECT_NE(why.find("l_sole"), std::string::npos) << why;
  EXPECT_NE(why.find("1.01 s old"), std::string::npos) << why;
  const std::string other[2] = {"l_sole", "r_foot"};
  EXPECT_EQ(measuredStanceFromTf(tree.tf, "map", other, ros::Time(20.3), 0.5, p, &l, &r, &why),
            SoleLookupStatus::kNoTransform);
  EXPECT_NE(why.find("r_foot"), std::string::npos) << why;
  Tree lifted(-0.6);  // the left sole 10 cm up: a foot in the air
  EXPECT_EQ(measuredStanceFromTf(lifted.tf, "map", kSoles, ros::Time(20.3), 0.5, p, &l, &r, &why),
            SoleLookupStatus::kInvalidStance);
  EXPECT_NE(why.find("off the floor"), std::string::npos) << why;
  EXPECT_EQ(l.pose.x, 7.0);
}
