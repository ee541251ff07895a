// Every travelling message must survive ROS serialization unchanged.
#include <gtest/gtest.h>
#include <replan_msgs/Contacts.h>
#include <replan_msgs/ControllerState.h>
#include <replan_msgs/FloorZones.h>
#include <replan_msgs/Footsteps.h>
#include <replan_msgs/Goal.h>
#include <replan_msgs/LowerBodyTrajectory.h>
#include <replan_msgs/Obstacles3D.h>
#include <replan_msgs/PlannerStatus.h>
#include <replan_msgs/ServerStatus.h>
#include <replan_msgs/StartSignal.h>
#include <ros/serialization.h>

template <typename M>
M roundTrip(const M& in) {
  const uint32_t size = ros::serialization::serializationLength(in);
  std::vector<uint8_t> buffer(size);
  ros::serialization::OStream out(buffer.data(), size);
  ros::serialization::serialize(out, in);
  M result;
  ros::serialization::IStream is(buffer.data(), size);
  ros::serialization::deserialize(is, result);
  return result;
}

TEST(Serialization, TrajectoryRoundTrips) {
  replan_msgs::LowerBodyTrajectory t;
  t.header.frame_id = "map";
  t.header.stamp = ros::Time(12, 345);
  t.id = 7;
  t.start_index = 1234567890123LL;
  t.dt = 0.005;
  for (int i = 0; i < 12; ++i) t.joint_names.push_back("j" + std::to_string(i));
  for (int k = 0; k < 50; ++k) {
    replan_msgs::LowerBodySample s;
    for (int i = 0; i < 12; ++i) s.leg_positions.push_back(0.01 * k + i);
    s.base_pose.position.z = 0.7;
    s.base_pose.orientation.w = 1.0;
    s.com.x = 0.001 * k;
    s.zmp.y = -0.095;
    s.support = replan_msgs::LowerBodySample::SUPPORT_RIGHT;
    s.step_index = k / 10;
    t.samples.push_back(s);
  }
  const auto r = roundTrip(t);
  EXPECT_EQ(r, t);
  EXPECT_EQ(r.samples[49].leg_positions[11], t.samples[49].leg_positions[11]);
  EXPECT_EQ(r.start_index, 1234567890123LL);
}

TEST(Serialization, FlowsRoundTrip) {
  replan_msgs::Obstacles3D o;
  o.header.frame_id = "map";
  replan_msgs::Obstacle3D box;
  box.id = "bar";
  box.shape = replan_msgs::Obstacle3D::BOX;
  box.size = {0.05, 1.5, 0.05};
  box.pose.orientation.w = 1;
  o.obstacles.push_back(box);
  EXPECT_EQ(roundTrip(o), o);

  replan_msgs::Footsteps f;
  f.plan_id = 3;
  f.first_uncommitted = 2;
  replan_msgs::Footstep step;
  step.side = replan_msgs::Footstep::RIGHT;
  step.x = 0.2;
  step.apex_height = 0.25;
  f.steps.assign(4, step);
  EXPECT_EQ(roundTrip(f), f);

  replan_msgs::FloorZones z;
  replan_msgs::FloorZone zone;
  zone.id = "wet";
  zone.polygon.points.resize(4);
  zone.polygon.points[2].x = 2.6f;
  z.zones.push_back(zone);
  EXPECT_EQ(roundTrip(z), z);

  replan_msgs::Goal g;
  g.x = 5.0;
  g.yaw = -1.2;
  EXPECT_EQ(roundTrip(g), g);
  replan_msgs::StartSignal s;
  s.command = replan_msgs::StartSignal::STOP;
  EXPECT_EQ(roundTrip(s), s);

  replan_msgs::ControllerState c;
  c.cycle = 6300;
  c.lateness_histogram.assign(64, 3);
  c.realtime_scheduling = true;
  EXPECT_EQ(roundTrip(c), c);
  replan_msgs::PlannerStatus p;
  p.replan_reason = "obstacle moved";
  EXPECT_EQ(roundTrip(p), p);
  replan_msgs::ServerStatus v;
  v.verdict = replan_msgs::ServerStatus::REJECTED_TOO_LATE;
  v.rejected_by_verdict.assign(7, 1);
  EXPECT_EQ(roundTrip(v), v);
  replan_msgs::Contacts ct;
  ct.contacts.resize(2);
  ct.contacts[1].depth = 0.003;
  EXPECT_EQ(roundTrip(ct), ct);
}

TEST(Serialization, TruncatedBufferThrows) {
  replan_msgs::Goal g;
  g.header.frame_id = "map";
  const uint32_t size = ros::serialization::serializationLength(g);
  std::vector<uint8_t> buffer(size);
  ros::serialization::OStream out(buffer.data(), size);
  ros::serialization::serialize(out, g);
  replan_msgs::Goal result;
  ros::serialization::IStream is(buffer.data(), size - 4);
  EXPECT_THROW(ros::serialization::deserialize(is, result), ros::serialization::StreamOverrunException);
}
