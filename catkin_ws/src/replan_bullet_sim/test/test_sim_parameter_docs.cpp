// docs/PARAMETERS.md's simulator section is what the simulator's tables generate. Regenerate it with
//   REPLAN_WRITE_PARAMETER_DOCS=1 catkin_ws/devel/lib/replan_bullet_sim/test_sim_parameter_docs
#include <gtest/gtest.h>

#include "../src/node/sim_node_parameters.h"
#include "replan_bullet_sim/depth_camera.h"
#include "replan_bullet_sim/mocap_emulator.h"
#include "replan_bullet_sim/simulated_world.h"
#include "replan_core/common/parameter_docs.h"

using namespace replan;
using namespace replan::sim;

TEST(ParameterDocs, TheSimulatorSectionIsGeneratedFromTheTables) {
  std::string body =
      "The simulator node (`replan_bullet_sim/bullet_sim`, `replan_bringup/config/sim.yaml`) also reads "
      "`~scenario`, `~robot`, `~result_path`, `~camera/enabled`, `~camera/link` and `~camera/offset`.\n\n"
      "Node (SimNodeParameters):\n\n";
  body += parameterMarkdown(SimNodeParameters::parameterTable(), SimNodeParameters());
  body += "\nPhysics (WorldOptions):\n\n";
  body += parameterMarkdown(WorldOptions::parameterTable(), WorldOptions());
  body += "\nRobot bodies (HumanoidOptions):\n\n";
  body += parameterMarkdown(HumanoidOptions::parameterTable(), HumanoidOptions(), "humanoid/");
  body += "\nJoint servos (ServoOptions; position_gain x time_step <= 0.5):\n\n";
  body += parameterMarkdown(ServoOptions::parameterTable(), ServoOptions(), "servo/");
  body += "\nMotion capture (MocapOptions):\n\n";
  body += parameterMarkdown(MocapOptions::parameterTable(), MocapOptions(), "mocap/");
  body += "\nDepth camera (DepthCameraOptions):\n\n";
  body += parameterMarkdown(DepthCameraOptions::parameterTable(), DepthCameraOptions(), "camera/");
  std::string why;
  EXPECT_TRUE(checkParameterDoc(REPLAN_PARAMETER_DOCS, "simulator", body, &why)) << why;
}

TEST(ParameterDocs, SensorRangesComeFromTheTables) {
  MocapOptions m;
  std::string error;
  EXPECT_TRUE(m.validate(&error)) << error;
  m.rate_hz = 0.0;  // (0, 1000]: open at 0
  EXPECT_FALSE(m.validate(&error));
  EXPECT_NE(error.find("'rate'"), std::string::npos) << error;
  DepthCameraOptions c;
  EXPECT_TRUE(c.validate(&error)) << error;
  c.min_range = c.max_range;  // each in its range, but not below max_range
  EXPECT_FALSE(c.validate(&error));
}

TEST(ParameterDocs, PhysicsRangesComeFromTheTables) {
  WorldOptions w;
  std::string error;
  EXPECT_TRUE(w.validate(&error)) << error;
  w.humanoid.collision_margin = 0.06;  // [0, 0.05] m
  EXPECT_FALSE(w.validate(&error));
  EXPECT_NE(error.find("humanoid parameter 'collision_margin'"), std::string::npos) << error;
  w = WorldOptions();
  w.solver_iterations = 0;  // [1, 1000]
  EXPECT_FALSE(w.validate(&error));
  EXPECT_NE(error.find("'solver_iterations'"), std::string::npos) << error;
  w = WorldOptions();
  w.servo.position_gain = 600.0;  // in its range, but 600 x 0.001 s > 0.5
  EXPECT_FALSE(w.validate(&error));
  EXPECT_NE(error.find("times time_step"), std::string::npos) << error;
}
