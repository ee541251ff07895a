// docs/PARAMETERS.md's simulator section is what the simulator's tables generate. Regenerate it with
//   REPLAN_WRITE_PARAMETER_DOCS=1 catkin_ws/devel/lib/replan_bullet_sim/test_sim_parameter_docs
#include <gtest/gtest.h>

#include "../src/node/sim_node_parameters.h"
#include "replan_bullet_sim/depth_camera.h"
#include "replan_bullet_sim/mocap_emulator.h"
#include "replan_core/common/parameter_docs.h"

using namespace replan;
using namespace replan::sim;

TEST(ParameterDocs, TheSimulatorSectionIsGeneratedFromTheTables) {
  std::string body =
      "The simulator node (`replan_bullet_sim/bullet_sim`, `replan_bringup/config/sim.yaml`) also reads "
      "`~scenario`, `~robot`, `~result_path`, `~camera/enabled`, `~camera/link`, `~camera/offset` and the physics "
      "(`~time_step`, `~solver_iterations`, `~ground_friction`, `~robot_friction`, `~collision_margin`, "
      "`~self_collision`, `~servo/*`), which WorldOptions::validate() checks.\n\nNode (SimNodeParameters):\n\n";
  body += parameterMarkdown(SimNodeParameters::parameterTable(), SimNodeParameters());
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
