// Obstacles, contacts, falls, floor zones, motion capture, depth camera and the run result.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include "replan_bullet_sim/contact_monitor.h"
#include "replan_bullet_sim/depth_camera.h"
#include "replan_bullet_sim/fall_detector.h"
#include "replan_bullet_sim/floor_zone_monitor.h"
#include "replan_bullet_sim/mocap_emulator.h"
#include "replan_bullet_sim/process_cpu.h"
#include "replan_bullet_sim/run_report.h"
#include "replan_bullet_sim/simulated_world.h"
#include "replan_bullet_sim/standing_posture.h"

using namespace replan;
using namespace replan::sim;

namespace {

Eigen::Isometry3d at(double x, double y, double z, double yaw = 0.0) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

struct StandingWorld {
  std::shared_ptr<const Robot> robot;
  SimulatedWorld world;
  Eigen::Isometry3d base;
  Eigen::VectorXd q;
  StandingWorld() {
    std::string error;
    robot = loadRobotShared("hrp2c", &error);
    EXPECT_TRUE(robot) << error;
    EXPECT_EQ(world.init(robot, WorldOptions(), &error), WorldStatus::kOk) << error;
    EXPECT_TRUE(standingPosture(*robot, Pose2D(), &base, &q, &error)) << error;
    EXPECT_TRUE(world.humanoid().setState(base, q));
    world.motors().setTargets(q, Eigen::VectorXd::Zero(q.size()));
  }
};

TEST(ContactMonitor, CountsTouchingObstaclesOncePerEventWithLinkAndDepth) {
  StandingWorld s;
  std::string error;
  // A static box overlapping the left foot's toe by 1 cm, and a kinematic box far away that then hits the chest.
  ObstacleBody toe;
  toe.id = "toe_box";
  toe.size = Eigen::Vector3d(0.1, 0.1, 0.1);
  toe.pose = at(0.12 + 0.05 - 0.01, 0.095, 0.05);
  ASSERT_EQ(s.world.addObstacle(toe, &error), 0) << error;
  ObstacleBody pusher;
  pusher.id = "pusher";
  pusher.kinematic = true;
  pusher.size = Eigen::Vector3d(0.2, 0.6, 0.3);
  pusher.pose = at(2.0, 0.0, 1.0);
  ASSERT_EQ(s.world.addObstacle(pusher, &error), 1) << error;
  ContactMonitor monitor(static_cast<int>(s.robot->model.links().size()), s.world.numObstacles());
  ActiveContact first;
  for (int i = 0; i < 200; ++i) {
    s.world.step();
    if (monitor.update(s.world.time(), s.world.contacts()) > 0) first = monitor.active()[0];
  }
  ASSERT_EQ(monitor.totalEvents(), 1u);
  const int foot_link = s.robot->model.linkIndex("l_foot_link");
  EXPECT_EQ(first.obstacle, 0);
  EXPECT_EQ(s.world.humanoid().binding(first.link).body, s.world.humanoid().binding(foot_link).body);
  EXPECT_GT(monitor.maxDepth(), 0.0);
  EXPECT_LT(monitor.maxDepth(), 0.02);
  // Sweep the pusher through the chest: a second, distinct event.
  for (int i = 0; i < 600; ++i) {
    s.world.setObstaclePose(1, at(2.0 - 2.0 * i / 600.0 * 0.9, 0.0, 1.0));
    s.world.step();
    monitor.update(s.world.time(), s.world.contacts());
  }
  EXPECT_EQ(monitor.totalEvents(), 2u);
}

TEST(FallDetector, LatchesOnLowWaistOrTilt) {
  FallDetector d(FallOptions{0.4, 0.6});
  EXPECT_FALSE(d.update(0.0, at(0, 0, 0.7)));
  Eigen::Isometry3d tilted = at(0, 0, 0.7);
  tilted.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_TRUE(d.update(1.0, tilted));
  EXPECT_NE(d.reason().find("tilt"), std::string::npos);
  EXPECT_TRUE(d.update(2.0, at(0, 0, 0.7)));
  EXPECT_DOUBLE_EQ(d.fallTime(), 1.0);
  FallDetector low;
  EXPECT_TRUE(low.update(0.5, at(0, 0, 0.2)));
  EXPECT_NE(low.reason().find("waist"), std::string::npos);
}

TEST(FallDetector, AnUncontrolledRobotFallsInPhysics) {
  StandingWorld s;
  FallDetector d(FallOptions{0.4, 0.6});
  const int knee = s.robot->model.joints()[s.robot->model.jointIndex("l_knee")].q_index;
  const int rknee = s.robot->model.joints()[s.robot->model.jointIndex("r_knee")].q_index;
  Eigen::VectorXd crouch = s.q;
  crouch[knee] = crouch[rknee] = 2.5;  // knees fully bent without moving the hips and ankles: tips over
  s.world.motors().setTargets(crouch, Eigen::VectorXd::Zero(s.q.size()));
  for (int i = 0; i < 4000 && !d.fallen(); ++i) {
    s.world.step();
    d.update(s.world.time(), s.world.humanoid().basePose());
  }
  EXPECT_TRUE(d.fallen()) << "base z " << s.world.humanoid().basePose().translation().z();
}

TEST(FloorZoneMonitor, CountsEachTouchdownOnAZoneOnce) {
  EXPECT_TRUE(soleOverlapsPolygon(at(0, 0, 0), 0.24, 0.14, {{0.1, -1}, {0.5, -1}, {0.5, 1}, {0.1, 1}}));
  EXPECT_FALSE(soleOverlapsPolygon(at(0, 0, 0), 0.24, 0.14, {{0.13, -1}, {0.5, -1}, {0.5, 1}, {0.13, 1}}));
  // Rotated 90°: the sole's length lies along y, so a zone 0.1 m ahead in x no longer overlaps.
  EXPECT_FALSE(soleOverlapsPolygon(at(0, 0, 0, M_PI / 2), 0.24, 0.14, {{0.08, -1}, {0.5, -1}, {0.5, 1}, {0.08, 1}}));
  // A small zone strictly inside the sole.
  EXPECT_TRUE(soleOverlapsPolygon(at(0, 0, 0), 0.24, 0.14, {{-0.01, -0.01}, {0.01, -0.01}, {0.0, 0.01}}));
  FloorZoneMonitor m({{"wet", {{1.0, -1.0}, {1.4, -1.0}, {1.4, 1.0}, {1.0, 1.0}}}}, 0.24, 0.14);
  Eigen::Isometry3d soles[2] = {at(1.2, 0.1, 0), at(0.0, -0.1, 0)};
  bool down[2] = {false, true};
  EXPECT_EQ(m.update(0.0, soles, down), 0);  // swinging over the zone is allowed
  down[0] = true;
  EXPECT_EQ(m.update(0.1, soles, down), 1);
  EXPECT_EQ(m.update(0.2, soles, down), 0);
  down[0] = false;
  m.update(0.3, soles, down);
  down[0] = true;
  EXPECT_EQ(m.update(0.4, soles, down), 1);
  EXPECT_EQ(m.violations(), 2);
  ASSERT_EQ(m.log().size(), 2u);
  EXPECT_NE(m.log()[0].find("left foot on wet"), std::string::npos);
}

TEST(MocapEmulator, DeliversAtTheRateAfterTheLatencyWithNoiseAndDropouts) {
  MocapOptions o;
  o.rate_hz = 100.0;
  o.latency_s = 0.03;
  o.position_noise_m = 0.002;
  o.dropout_probability = 0.1;
  o.seed = 42;
  MocapEmulator mocap(o);
  const std::vector<Eigen::Isometry3d> truth = {at(1, 2, 0.5), at(-1, 0, 0.3)};
  int delivered = 0;
  double sum_sq = 0.0;
  int samples = 0;
  for (int k = 0; k < 10000; ++k) {  // 10 s at 1 kHz
    const double t = k * 0.001;
    if (mocap.due(t)) mocap.capture(t, truth);
    MocapFrame f;
    while (mocap.deliver(t, &f)) {
      ++delivered;
      EXPECT_NEAR(t - f.capture_time, 0.03, 1e-6);
      for (size_t i = 0; i < f.obstacles.size(); ++i) {
        sum_sq += (f.poses[i].translation() - truth[f.obstacles[i]].translation()).squaredNorm();
        ++samples;
      }
    }
  }
  EXPECT_NEAR(mocap.frames(), 1000u, 2u);
  EXPECT_NEAR(delivered, 997, 3);
  EXPECT_NEAR(static_cast<double>(mocap.dropped()) / (2 * mocap.frames()), 0.1, 0.02);
  EXPECT_NEAR(std::sqrt(sum_sq / samples / 3.0), 0.002, 0.0002);
}

TEST(DepthCamera, SeesABoxAtItsDistanceAndNotTheRobot) {
  StandingWorld s;
  std::string error;
  ObstacleBody wall;
  wall.id = "wall";
  wall.size = Eigen::Vector3d(0.1, 2.0, 2.0);
  wall.pose = at(2.05, 0.0, 1.0);  // front face at x = 2.0
  ASSERT_EQ(s.world.addObstacle(wall, &error), 0) << error;
  DepthCameraOptions o;
  o.width = 16;
  o.height = 12;
  DepthCamera camera(o);
  std::vector<Eigen::Vector3f> points;
  camera.render(s.world, at(0.5, 0.0, 1.2), &points);
  ASSERT_EQ(points.size(), 16u * 12u);
  for (const auto& p : points) EXPECT_NEAR(p.x(), 1.5, 1e-3);
  // Looking back at the robot from the front sees nothing: the robot is not in the sensor's mask.
  camera.render(s.world, at(1.0, 0.0, 1.0, M_PI), &points);
  EXPECT_TRUE(points.empty());
}

TEST(RunReport, JsonHasTheDesignFields) {
  RunResult r;
  r.scenario = "bar \"quoted\"";
  r.reached_goal = true;
  r.time_to_goal_s = 31.5;
  r.replan_latencies_ms = {1, 2, 3, 4, 100};
  r.controller.cycles = 6300;
  r.committed_steps_saved = 2;
  r.committed_steps_lost = 1;
  const YAML::Node j = YAML::Load(toJson(r));
  EXPECT_EQ(j["committed_steps_saved"].as<int>(), 2);
  EXPECT_EQ(j["committed_steps_lost"].as<int>(), 1);
  EXPECT_EQ(j["scenario"].as<std::string>(), "bar \"quoted\"");
  EXPECT_TRUE(j["reached_goal"].as<bool>());
  EXPECT_FALSE(j["fell"].as<bool>());
  for (const char* key : {"robot_obstacle_contacts", "floor_zone_violations", "time_to_goal_s", "steps_executed",
                          "replans", "trajectories_rejected"})
    EXPECT_TRUE(j[key].IsDefined()) << key;
  EXPECT_DOUBLE_EQ(j["replan_latency_ms"]["p50"].as<double>(), 3.0);
  EXPECT_DOUBLE_EQ(j["replan_latency_ms"]["p95"].as<double>(), 100.0);
  EXPECT_DOUBLE_EQ(j["replan_latency_ms"]["max"].as<double>(), 100.0);
  EXPECT_EQ(j["replan_latency_samples"].as<int>(), 5);
  // No goal query was timed: zeros, apart from the replanning latency.
  EXPECT_EQ(j["goal_latency_samples"].as<int>(), 0);
  EXPECT_DOUBLE_EQ(j["goal_latency_ms"]["max"].as<double>(), 0.0);
  r.goal_latencies_ms = {250, 40};
  const YAML::Node g = YAML::Load(toJson(r));
  EXPECT_DOUBLE_EQ(g["goal_latency_ms"]["p50"].as<double>(), 40.0);
  EXPECT_DOUBLE_EQ(g["goal_latency_ms"]["max"].as<double>(), 250.0);
  EXPECT_DOUBLE_EQ(g["replan_latency_ms"]["max"].as<double>(), 100.0);
  // No reaction had a warning time: nulls, not a figure; then the smallest, the median and the largest.
  EXPECT_EQ(j["warning_time_samples"].as<int>(), 0);
  EXPECT_TRUE(j["warning_time_s"]["min"].IsNull());
  r.warning_times_s = {1.2, 0.35, 2.0};
  const YAML::Node w = YAML::Load(toJson(r));
  EXPECT_EQ(w["warning_time_samples"].as<int>(), 3);
  EXPECT_DOUBLE_EQ(w["warning_time_s"]["min"].as<double>(), 0.35);
  EXPECT_DOUBLE_EQ(w["warning_time_s"]["p50"].as<double>(), 1.2);
  EXPECT_DOUBLE_EQ(w["warning_time_s"]["max"].as<double>(), 2.0);
  EXPECT_EQ(j["controller"]["cycles"].as<int>(), 6300);
  for (const char* key : {"p50", "p99", "p999", "max"}) EXPECT_TRUE(j["controller"]["lateness_us"][key].IsDefined());
  EXPECT_TRUE(j["controller"]["late_cycles_over_2_5ms"].IsDefined());
  EXPECT_TRUE(j["final_pose_error"]["xy"].IsDefined());
  EXPECT_TRUE(j["final_pose_error"]["yaw"].IsDefined());
  r.time_to_goal_s = -1.0;
  EXPECT_TRUE(YAML::Load(toJson(r))["time_to_goal_s"].IsNull());
  for (const char* key : {"p99", "max"}) EXPECT_TRUE(j["sim_lag_ms"][key].IsDefined()) << key;
  EXPECT_TRUE(j["sim_behind_real_time_s"].IsDefined());
  // The CPU budget: null when not measured, else the nodes' figures as CpuBudget writes them.
  EXPECT_TRUE(j["cpu"].IsNull());
  CpuBudget budget;
  budget.start({{"/replan/controller", getpid()}}, 10.0, 0.0);
  budget.finish({{"/replan/controller", getpid()}}, 14.0, 2.0);
  r.cpu_budget_json = budget.toJson();
  const YAML::Node c = YAML::Load(toJson(r))["cpu"];
  EXPECT_DOUBLE_EQ(c["window_s"].as<double>(), 4.0);
  EXPECT_EQ(c["nodes"]["/replan/controller"]["pid"].as<int>(), getpid());
  EXPECT_GE(c["nodes"]["/replan/controller"]["core_share"].as<double>(), 0.0);
  EXPECT_DOUBLE_EQ(c["sim_window_s"].as<double>(), 2.0);
  EXPECT_NEAR(c["nodes"]["/replan/controller"]["core_share_real_time"].as<double>(),
              2.0 * c["nodes"]["/replan/controller"]["core_share"].as<double>(), 2e-3);
}

}  // namespace
