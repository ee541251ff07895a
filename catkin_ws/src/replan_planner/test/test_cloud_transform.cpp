// Point clouds from a sensor frame: the tf lookup at the cloud's stamp, its failures, the points in the map.
#include <gtest/gtest.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>
#include <limits>

#include "replan_core/environment/occupancy_map.h"
#include "replan_planner/cloud_transform.h"
#include "transform_message.h"

using namespace replan;

namespace {

using replan::testing::transform;

sensor_msgs::PointCloud2 cloud(const std::string& frame, double t, const std::vector<Eigen::Vector3f>& points) {
  sensor_msgs::PointCloud2 c;
  c.header.frame_id = frame;
  c.header.stamp = ros::Time(t);
  sensor_msgs::PointCloud2Modifier mod(c);
  mod.setPointCloud2FieldsByString(1, "xyz");
  mod.resize(points.size());
  sensor_msgs::PointCloud2Iterator<float> x(c, "x"), y(c, "y"), z(c, "z");
  for (const auto& p : points) {
    *x = p.x();
    *y = p.y();
    *z = p.z();
    ++x;
    ++y;
    ++z;
  }
  return c;
}

std_msgs::Header header(const std::string& frame, double t) {
  std_msgs::Header h;
  h.frame_id = frame;
  h.stamp = ros::Time(t);
  return h;
}

// The simulator's tree: map -> odom (static) -> base_link (moving) -> head_camera (static).
struct Tree {
  tf2::BufferCore tf{ros::Duration(10.0)};
  Tree() {
    EXPECT_TRUE(tf.setTransform(transform("map", "odom", 0.0, 0.0, 0.0, 0.0, 0.0), "test", true));
    // The robot walks 1 m along y between t = 10 and t = 11, facing +y.
    EXPECT_TRUE(tf.setTransform(transform("odom", "base_link", 10.0, 1.0, 0.0, 0.8, M_PI / 2), "test"));
    EXPECT_TRUE(tf.setTransform(transform("odom", "base_link", 11.0, 1.0, 1.0, 0.8, M_PI / 2), "test"));
    // The camera 0.7 m above the waist, looking 0.5 rad down.
    EXPECT_TRUE(tf.setTransform(transform("base_link", "head_camera", 0.0, 0.1, 0.0, 0.7, 0.0, 0.5), "test", true));
  }
};

}  // namespace

TEST(CloudTransform, CameraCloudLandsInTheMapCellsOfItsStamp) {
  Tree tree;
  // Camera at t = 10.5: base (1, 0.5, 0.8) facing +y, camera 0.1 m ahead (+y) and 0.7 m up: (1, 0.6, 1.5).
  Eigen::Isometry3d pose;
  std::string why;
  ASSERT_EQ(lookupSensorPose(tree.tf, "map", header("head_camera", 10.5), &pose, &why), CloudFrameStatus::kOk) << why;
  EXPECT_NEAR((pose.translation() - Eigen::Vector3d(1.0, 0.6, 1.5)).norm(), 0.0, 1e-9);
  // Along the optical axis (x), 1.5 m: pitched 0.5 rad down towards +y.
  const Eigen::Vector3d expected =
      Eigen::Vector3d(1.0, 0.6, 1.5) + 1.5 * Eigen::Vector3d(0.0, std::cos(0.5), -std::sin(0.5));
  const Eigen::Vector3d hit = pose * Eigen::Vector3d(1.5, 0.0, 0.0);
  EXPECT_NEAR((hit - expected).norm(), 0.0, 1e-9);

  // A small wall of points 1.5 m along the axis, one NaN among them: into the occupancy map.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Eigen::Vector3f> pts;
  for (int i = -5; i <= 5; ++i) pts.emplace_back(1.5f, 0.01f * i, 0.0f);
  pts.emplace_back(nan, 0.0f, 0.0f);
  pts.emplace_back(1.5f, nan, 0.0f);
  std::vector<Eigen::Vector3d> in_map;
  size_t non_finite = 0;
  ASSERT_TRUE(cloudPointsInMap(cloud("head_camera", 10.5, pts), pose, &in_map, &non_finite, &why)) << why;
  EXPECT_EQ(in_map.size(), 11u);
  EXPECT_EQ(non_finite, 2u);
  OccupancyMap map;
  CloudInsertion ins;
  ASSERT_EQ(map.insertPointCloud(in_map, pose.translation(), &ins, &why), MapStatus::kOk) << why;
  EXPECT_EQ(ins.points_rejected, 0u);  // the NaN ones never reached the map
  EXPECT_TRUE(map.isOccupied(expected));
  EXPECT_TRUE(map.isOccupied(expected + Eigen::Vector3d(0.05, 0.0, 0.0)));  // y in the camera is -x in the map
  // Where the same cloud would land if its frame were taken for the map's, and where the camera stands at t = 10
  // (0.5 m behind): nothing.
  EXPECT_FALSE(map.isOccupied(Eigen::Vector3d(1.5, 0.0, 0.0)));
  EXPECT_FALSE(map.isOccupied(expected - Eigen::Vector3d(0.0, 0.5, 0.0)));
  // The ray from the camera to the wall is free.
  EXPECT_FALSE(map.isOccupied(0.5 * (pose.translation() + expected)));
}

TEST(CloudTransform, TheMapFrameNeedsNoTf) {
  tf2::BufferCore empty;
  Eigen::Isometry3d pose;
  std::string why;
  EXPECT_EQ(lookupSensorPose(empty, "map", header("map", 3.0), &pose, &why), CloudFrameStatus::kOk);
  EXPECT_TRUE(pose.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(lookupSensorPose(empty, "map", header("/map", 3.0), &pose, &why), CloudFrameStatus::kOk);
}

TEST(CloudTransform, UnknownOrDisconnectedFramesAreRejectedWithTheirName) {
  Tree tree;
  Eigen::Isometry3d pose;
  std::string why;
  EXPECT_EQ(lookupSensorPose(tree.tf, "map", header("nowhere", 10.5), &pose, &why), CloudFrameStatus::kUnknownFrame);
  EXPECT_NE(why.find("nowhere"), std::string::npos) << why;
  EXPECT_TRUE(tree.tf.setTransform(transform("island", "island_camera", 0.0, 0, 0, 0, 0), "test", true));
  why.clear();
  EXPECT_EQ(lookupSensorPose(tree.tf, "map", header("island_camera", 10.5), &pose, &why),
            CloudFrameStatus::kUnknownFrame);
  EXPECT_NE(why.find("island_camera"), std::string::npos) << why;
  why.clear();
  EXPECT_EQ(lookupSensorPose(tree.tf, "map", header("", 10.5), &pose, &why), CloudFrameStatus::kEmptyFrame);
  EXPECT_FALSE(why.empty());
}

TEST(CloudTransform, AStampAheadOfTfWaitsAndOneBehindItsBufferIsTooOld) {
  Tree tree;
  Eigen::Isometry3d pose;
  std::string why;
  EXPECT_EQ(lookupSensorPose(tree.tf, "map", header("head_camera", 11.2), &pose, &why), CloudFrameStatus::kWait);
  // tf catches up: the same cloud goes through, at the pose of its own stamp (not the latest one).
  EXPECT_TRUE(tree.tf.setTransform(transform("odom", "base_link", 12.0, 1.0, 2.0, 0.8, M_PI / 2), "test"));
  ASSERT_EQ(lookupSensorPose(tree.tf, "map", header("head_camera", 11.2), &pose, &why), CloudFrameStatus::kOk) << why;
  EXPECT_NEAR(pose.translation().y(), 1.2 + 0.1, 1e-9);
  // Older than the first sample tf holds.
  why.clear();
  EXPECT_EQ(lookupSensorPose(tree.tf, "map", header("head_camera", 9.0), &pose, &why), CloudFrameStatus::kTooOld);
  EXPECT_FALSE(why.empty());
}

TEST(CloudTransform, TransformsMustBeFiniteWithUnitQuaternions) {
  geometry_msgs::Transform t;
  t.rotation.w = 1.0;
  Eigen::Isometry3d iso;
  std::string why;
  EXPECT_TRUE(isometryFromMsg(t, &iso, &why)) << why;
  t.rotation.w = 0.5;  // norm 0.5: not a rotation
  EXPECT_FALSE(isometryFromMsg(t, &iso, &why));
  EXPECT_FALSE(why.empty());
  t.rotation.w = 1.0;
  t.translation.y = std::numeric_limits<double>::infinity();
  why.clear();
  EXPECT_FALSE(isometryFromMsg(t, &iso, &why));
  EXPECT_FALSE(why.empty());
  // A quaternion within tolerance of unit length is normalised: the rotation stays orthonormal.
  t.translation.y = 0.0;
  t.rotation.w = std::cos(0.3) * 1.0004;
  t.rotation.z = std::sin(0.3) * 1.0004;
  ASSERT_TRUE(isometryFromMsg(t, &iso, &why)) << why;
  EXPECT_NEAR((iso.linear() * iso.linear().transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
  // A non-finite sensor pose never moves points.
  std::vector<Eigen::Vector3d> pts;
  size_t non_finite = 0;
  iso.translation().x() = std::numeric_limits<double>::quiet_NaN();
  why.clear();
  EXPECT_FALSE(cloudPointsInMap(cloud("head_camera", 1.0, {Eigen::Vector3f(1, 0, 0)}), iso, &pts, &non_finite, &why));
  EXPECT_FALSE(why.empty());
}
