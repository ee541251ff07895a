// The scenario file contract of docs/DESIGN.md ("Scenario file"): defaults, scripted motion, and errors naming file,
// line and key.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "replan_core/scenario/scenario.h"

using namespace replan;

namespace {

std::string writeFile(const std::string& name, const std::string& body) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << body;
  return path;
}

const char* kDesignExample = R"(name: bar_then_sliding_box
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 5.0, y: 0.0, yaw: 0.0}
goal_tolerance: {xy: 0.10, yaw: 0.15}
time_limit: 120
obstacles:
  - id: bar
    shape: box
    size: [0.05, 1.5, 0.05]
    pose: {x: 1.5, y: 0.0, z: 0.025, roll: 0.0, pitch: 0.0, yaw: 0.0}
  - id: box
    shape: box
    size: [0.4, 0.4, 0.6]
    pose: {x: 3.2, y: 1.2, z: 0.3}
    trajectory:
      - {t: 6.0, x: 3.2, y: 1.2, z: 0.3}
      - {t: 9.0, x: 3.2, y: 0.0, z: 0.3}
  - id: pendulum
    shape: box
    size: [0.08, 0.08, 1.2]
    pose: {x: 4.5, y: 0.0, z: 1.6}
    swing:
      pivot: {x: 4.5, y: 0.0, z: 2.2}
      axis_yaw: 0.0
      amplitude: 0.9
      period: 4.0
      phase: 0.0
      start: 0.0
  - id: chair
    shape: mesh
    file: meshes/chair.stl
    scale: 1.0
    pose: {x: 4.0, y: -0.8, z: 0.0}
floor_zones:
  - id: wet_floor
    polygon: [[2.2, -0.6], [2.6, -0.6], [2.6, 0.6], [2.2, 0.6]]
goal_changes:
  - {t: 30.0, x: 0.0, y: 2.0, yaw: 1.57}
)";

class ScenarioTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string dir = ::testing::TempDir() + "/meshes";
    std::system(("mkdir -p " + dir).c_str());
    std::ofstream(dir + "/chair.stl") << "solid chair\nendsolid chair\n";
  }
  std::string expectError(const std::string& body) {
    Scenario s;
    s.name = "untouched";
    std::string error;
    EXPECT_NE(loadScenario(writeFile("bad.yaml", body), &s, &error), ScenarioStatus::kOk) << body;
    EXPECT_EQ(s.name, "untouched");
    return error;
  }
};

}  // namespace

TEST_F(ScenarioTest, DesignExampleLoads) {
  Scenario s;
  std::string error;
  ASSERT_EQ(loadScenario(writeFile("example.yaml", kDesignExample), &s, &error), ScenarioStatus::kOk) << error;
  EXPECT_EQ(s.name, "bar_then_sliding_box");
  EXPECT_EQ(s.robot, "hrp2c");
  EXPECT_DOUBLE_EQ(s.goal.x, 5.0);
  ASSERT_EQ(s.obstacles.size(), 4u);
  EXPECT_EQ(s.obstacles[0].size, (std::vector<double>{0.05, 1.5, 0.05}));
  ASSERT_TRUE(s.obstacles[2].swing.has_value());
  EXPECT_DOUBLE_EQ(s.obstacles[2].swing->period, 4.0);
  EXPECT_EQ(s.obstacles[3].shape, ScenarioObstacle::Shape::kMesh);
  EXPECT_EQ(s.obstacles[3].mesh_file, ::testing::TempDir() + "/meshes/chair.stl");
  ASSERT_EQ(s.floor_zones.size(), 1u);
  EXPECT_EQ(s.floor_zones[0].polygon.size(), 4u);
  ASSERT_EQ(s.goal_changes.size(), 1u);
  EXPECT_NEAR(s.goalAt(29.9).x, 5.0, 1e-12);
  EXPECT_NEAR(s.goalAt(30.0).y, 2.0, 1e-12);
}

TEST_F(ScenarioTest, OmittedFieldsTakeTheirDefaults) {
  Scenario s;
  std::string error;
  ASSERT_EQ(loadScenario(writeFile("min.yaml", "name: m\nstart: {x: 0, y: 0}\ngoal: {x: 1, y: 2}\n"), &s, &error),
            ScenarioStatus::kOk)
      << error;
  EXPECT_EQ(s.robot, "hrp2c");
  EXPECT_DOUBLE_EQ(s.goal_tolerance_xy, 0.10);
  EXPECT_DOUBLE_EQ(s.goal_tolerance_yaw, 0.15);
  EXPECT_DOUBLE_EQ(s.time_limit, 120.0);
  EXPECT_DOUBLE_EQ(s.goal.yaw, 0.0);
  EXPECT_TRUE(s.sensors.motion_capture);
  EXPECT_FALSE(s.sensors.depth_camera);
}

TEST_F(ScenarioTest, ScriptedMotionIsHeldThenLinearThenHeld) {
  Scenario s;
  std::string error;
  ASSERT_EQ(loadScenario(writeFile("example.yaml", kDesignExample), &s, &error), ScenarioStatus::kOk) << error;
  const ScenarioObstacle& box = s.obstacles[1];
  EXPECT_TRUE(box.moves());
  EXPECT_NEAR(box.poseAt(0.0).translation().y(), 1.2, 1e-12);
  EXPECT_NEAR(box.poseAt(5.0).translation().y(), 1.2, 1e-12);
  EXPECT_NEAR(box.poseAt(7.5).translation().y(), 0.6, 1e-12);
  EXPECT_NEAR(box.poseAt(9.0).translation().y(), 0.0, 1e-12);
  EXPECT_NEAR(box.poseAt(100.0).translation().y(), 0.0, 1e-12);
  EXPECT_NEAR(box.poseAt(7.5).translation().z(), 0.3, 1e-12);
}

TEST_F(ScenarioTest, WaypointsInheritOmittedFieldsAndRotate) {
  const std::string body =
      "name: r\nstart: {x: 0, y: 0}\ngoal: {x: 1, y: 0}\nobstacles:\n"
      "  - {id: door, shape: box, size: [1, 0.1, 2], pose: {x: 1, z: 1}, trajectory: [{t: 2, yaw: 1.0}, {t: 4, x: "
      "3}]}\n";
  Scenario s;
  std::string error;
  ASSERT_EQ(loadScenario(writeFile("rot.yaml", body), &s, &error), ScenarioStatus::kOk) << error;
  const auto& o = s.obstacles[0];
  EXPECT_NEAR(o.trajectory[0].pose.position.z(), 1.0, 1e-12);  // inherited from pose
  EXPECT_NEAR(o.trajectory[1].pose.rpy.z(), 1.0, 1e-12);       // inherited from the previous waypoint
  const Eigen::Isometry3d mid = o.poseAt(1.0);
  EXPECT_NEAR(Eigen::AngleAxisd(mid.linear()).angle(), 0.5, 1e-9);
  EXPECT_NEAR(o.poseAt(3.0).translation().x(), 2.0, 1e-12);
}

// A swing turns the obstacle about its pivot's axis from the rest pose: across y for axis_yaw 0, a quarter period
// after its start at the amplitude, held at its start pose before it; the bar's end stays at its distance from the
// pivot.
TEST_F(ScenarioTest, ASwingTurnsAboutThePivotFromTheRestPose) {
  const std::string body =
      "name: p\nstart: {x: 0, y: 0}\ngoal: {x: 4, y: 0}\nobstacles:\n"
      "  - id: bar\n    shape: box\n    size: [0.1, 0.1, 1.0]\n    pose: {x: 2.0, y: 0.0, z: 1.5}\n"
      "    swing: {pivot: {x: 2.0, y: 0.0, z: 2.0}, amplitude: 0.8, period: 4.0, start: 1.0}\n";
  Scenario s;
  std::string error;
  ASSERT_EQ(loadScenario(writeFile("swing.yaml", body), &s, &error), ScenarioStatus::kOk) << error;
  const ScenarioObstacle& bar = s.obstacles[0];
  ASSERT_TRUE(bar.swing.has_value());
  EXPECT_TRUE(bar.moves());
  EXPECT_NEAR(bar.poseAt(0.0).translation().y(), 0.0, 1e-12);  // before its start: the start's pose, at rest here
  EXPECT_NEAR(bar.poseAt(1.0).translation().z(), 1.5, 1e-12);
  // A quarter period on: turned by +0.8 rad about +x, the centre 0.5 m below the pivot swung to +y.
  const Eigen::Isometry3d top = bar.poseAt(2.0);
  EXPECT_NEAR(top.translation().x(), 2.0, 1e-12);
  EXPECT_NEAR(top.translation().y(), 0.5 * std::sin(0.8), 1e-12);
  EXPECT_NEAR(top.translation().z(), 2.0 - 0.5 * std::cos(0.8), 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(top.linear()).angle(), 0.8, 1e-9);
  // Half a period on, back through the rest pose; three quarters, on the other side.
  EXPECT_NEAR(bar.poseAt(3.0).translation().y(), 0.0, 1e-9);
  EXPECT_NEAR(bar.poseAt(4.0).translation().y(), -0.5 * std::sin(0.8), 1e-9);
  for (double t : {1.3, 2.7, 4.4}) EXPECT_NEAR((bar.poseAt(t).translation() - bar.swing->pivot).norm(), 0.5, 1e-12);
  // axis_yaw turns the axis: about +y, the bar swings along x (to -x first).
  const std::string along_y =
      "name: p\nstart: {x: 0, y: 0}\ngoal: {x: 4, y: 0}\nobstacles:\n"
      "  - {id: bar, shape: box, size: [0.1, 0.1, 1.0], pose: {x: 2.0, z: 1.5}, swing: {pivot: {x: 2.0, y: 0.0, "
      "z: 2.0}, axis_yaw: 1.5707963267948966, amplitude: 0.8, period: 4.0}}\n";
  ASSERT_EQ(loadScenario(writeFile("swing_y.yaml", along_y), &s, &error), ScenarioStatus::kOk) << error;
  EXPECT_NEAR(s.obstacles[0].poseAt(1.0).translation().x(), 2.0 - 0.5 * std::sin(0.8), 1e-9);
  EXPECT_NEAR(s.obstacles[0].poseAt(1.0).translation().y(), 0.0, 1e-9);
  // Damped: the amplitude decays by e over `damping` s.
  ObstacleSwing damped = *bar.swing;
  damped.damping = 3.0;
  EXPECT_NEAR(damped.angleAt(2.0), 0.8 * std::exp(-1.0 / 3.0), 1e-12);
  EXPECT_NEAR(damped.angleAt(6.0), 0.8 * std::exp(-5.0 / 3.0), 1e-12);
  EXPECT_NEAR(bar.swing->angleAt(6.0), 0.8, 1e-12);
}

TEST_F(ScenarioTest, ASwingIsValidated) {
  const std::string head =
      "name: x\nstart: {x: 0, y: 0}\ngoal: {x: 1, y: 0}\nobstacles:\n  - {id: a, shape: sphere, size: [0.1], pose: "
      "{z: 1}, ";
  std::string e = expectError(head + "swing: {amplitude: 0.5, period: 2}}\n");
  EXPECT_NE(e.find("obstacles.a.swing.pivot"), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
  e = expectError(head + "swing: {pivot: {x: 0, y: 0, z: 2}, amplitude: 2.0, period: 2}}\n");
  EXPECT_NE(e.find("obstacles.a.swing.amplitude"), std::string::npos) << e;
  e = expectError(head + "swing: {pivot: {x: 0, y: 0, z: 2}, amplitude: 0.5}}\n");
  EXPECT_NE(e.find("obstacles.a.swing.period"), std::string::npos) << e;
  e = expectError(head + "swing: {pivot: {x: 0, y: 0, z: 2}, amplitude: 0.5, period: 0}}\n");
  EXPECT_NE(e.find("obstacles.a.swing.period"), std::string::npos) << e;
  e = expectError(head + "swing: {pivot: {x: 0, y: 0, z: .inf}, amplitude: 0.5, period: 2}}\n");
  EXPECT_NE(e.find("obstacles.a.swing.pivot.z"), std::string::npos) << e;
  e = expectError(head + "swing: {pivot: {x: 0, y: 0, z: 2}, amplitude: 0.5, period: 2, damping: 0}}\n");
  EXPECT_NE(e.find("obstacles.a.swing.damping"), std::string::npos) << e;
  e = expectError(head + "swing: {pivot: {x: 0, y: 0, z: 2}, amplitude: 0.5, period: 2, decay: 3}}\n");
  EXPECT_NE(e.find("obstacles.a.swing.decay"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  e = expectError(head +
                  "trajectory: [{t: 1, x: 1}], swing: {pivot: {x: 0, y: 0, z: 2}, amplitude: 0.5, period: 2}}\n");
  EXPECT_NE(e.find("not both"), std::string::npos) << e;
}

TEST_F(ScenarioTest, UnknownKeyNamesFileLineAndKey) {
  const std::string error = expectError("name: x\nstart: {x: 0, y: 0}\ngoal: {x: 1, y: 0}\ngoal_tolerence: 0.1\n");
  EXPECT_NE(error.find("bad.yaml:4"), std::string::npos) << error;
  EXPECT_NE(error.find("goal_tolerence"), std::string::npos) << error;
  EXPECT_NE(error.find("unknown key"), std::string::npos) << error;
}

TEST_F(ScenarioTest, NestedUnknownKeyAndBadValues) {
  const std::string head = "name: x\nstart: {x: 0, y: 0}\ngoal: {x: 1, y: 0}\nobstacles:\n";
  std::string e = expectError(head + "  - {id: a, shape: box, size: [1, 1, 1], pose: {x: 0, hight: 2}}\n");
  EXPECT_NE(e.find("bad.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("obstacles.a.pose.hight"), std::string::npos) << e;
  e = expectError(head + "  - {id: a, shape: box, size: [1, 1], pose: {x: 0}}\n");
  EXPECT_NE(e.find("obstacles.a.size"), std::string::npos) << e;
  e = expectError(head + "  - {id: a, shape: box, size: [1, -1, 1], pose: {x: 0}}\n");
  EXPECT_NE(e.find("positive"), std::string::npos) << e;
  e = expectError(head + "  - {id: a, shape: cone, size: [1], pose: {x: 0}}\n");
  EXPECT_NE(e.find("cone"), std::string::npos) << e;
  e = expectError(head + "  - {id: a, shape: sphere, size: [1], pose: {x: .nan}}\n");
  EXPECT_NE(e.find("obstacles.a.pose.x"), std::string::npos) << e;
  EXPECT_NE(e.find("finite"), std::string::npos) << e;
  e = expectError(head + "  - {id: a, shape: sphere, size: [1], pose: {x: abc}}\n");
  EXPECT_NE(e.find("not a number"), std::string::npos) << e;
  e = expectError(head + "  - {id: a, shape: mesh, file: meshes/missing.stl, pose: {x: 0}}\n");
  EXPECT_NE(e.find("missing.stl"), std::string::npos) << e;
  EXPECT_NE(e.find("not found"), std::string::npos) << e;
  e = expectError(head +
                  "  - {id: a, shape: sphere, size: [1], pose: {x: 0}}\n  - {id: a, shape: sphere, size: [1], "
                  "pose: {x: 2}}\n");
  EXPECT_NE(e.find("duplicate"), std::string::npos) << e;
  e = expectError(head + "  - {id: a, shape: sphere, size: [1], pose: {x: 0}, trajectory: [{t: 3}, {t: 2}]}\n");
  EXPECT_NE(e.find("increase"), std::string::npos) << e;
}

TEST_F(ScenarioTest, MissingRequiredAndSyntaxErrors) {
  std::string e = expectError("name: x\nstart: {x: 0, y: 0}\n");
  EXPECT_NE(e.find("'goal'"), std::string::npos) << e;
  e = expectError(
      "name: x\nstart: {x: 0, y: 0}\ngoal: {x: 1, y: 0}\nfloor_zones:\n  - {id: z, polygon: [[0, 0], [1, 1], "
      "[2, 2]]}\n");
  EXPECT_NE(e.find("zero area"), std::string::npos) << e;
  e = expectError("name: x\nstart: {x: 0, y: [\n");
  EXPECT_NE(e.find("syntax"), std::string::npos) << e;
  Scenario s;
  EXPECT_EQ(loadScenario("/nonexistent/scenario.yaml", &s, &e), ScenarioStatus::kFileNotFound);
  e = expectError("name: x\nstart: {x: 0, y: 0}\ngoal: {x: 1, y: 0}\ntime_limit: -5\n");
  EXPECT_NE(e.find("time_limit"), std::string::npos) << e;
}
