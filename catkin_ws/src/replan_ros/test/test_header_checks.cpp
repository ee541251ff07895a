// The header checks every node applies where a message enters.
#include <gtest/gtest.h>

#include "replan_ros/header_checks.h"

using namespace replan;

TEST(HeaderChecks, UnknownFrameAndStampsGoingBackwardsAreRejected) {
  ros::Time::init();  // the far-future check reads ros::Time::now(); no node in this test
  std_msgs::Header h;
  h.frame_id = "odom";
  h.stamp = ros::Time(10.0);
  ros::Time last;
  std::string why;
  EXPECT_FALSE(checkHeader(h, "map", &last, &why));
  EXPECT_NE(why.find("frame_id"), std::string::npos) << why;
  EXPECT_TRUE(last.isZero());  // a rejected message does not move the clock
  h.frame_id = "map";
  EXPECT_TRUE(checkHeader(h, "map", &last, &why));
  EXPECT_TRUE(last.isZero());  // the node stores the stamp itself, once the whole message is valid
  last = h.stamp;
  h.stamp = ros::Time(9.0);
  EXPECT_FALSE(checkHeader(h, "map", &last, &why));
  EXPECT_NE(why.find("backwards"), std::string::npos) << why;
}

TEST(HeaderChecks, FarFutureStampsAndForeignFramesAreRejected) {
  ros::Time::init();
  std_msgs::Header h;
  h.frame_id = "map";
  h.stamp = ros::Time::now() + ros::Duration(2.0 * kMaxStampFuture);
  std::string why;
  EXPECT_FALSE(checkStamp(h, nullptr, &why));
  EXPECT_NE(why.find("future"), std::string::npos) << why;
  EXPECT_TRUE(checkFrame("map", "map", &why));
  EXPECT_FALSE(checkFrame("", "map", &why));
  EXPECT_NE(why.find("''"), std::string::npos) << why;
  EXPECT_FALSE(checkFrame("odom", "map", &why));
  EXPECT_NE(why.find("odom"), std::string::npos) << why;
}
