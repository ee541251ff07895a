// docs/PARAMETERS.md's controller section is what the controller's tables generate. Regenerate it with
//   REPLAN_WRITE_PARAMETER_DOCS=1 catkin_ws/devel/lib/replan_control/test_control_parameter_docs
#include <gtest/gtest.h>

#include "replan_control/control_loop.h"
#include "replan_control/ros/controller_node_parameters.h"
#include "replan_core/common/parameter_docs.h"

using namespace replan;
using namespace replan::control;

TEST(ParameterDocs, TheControllerSectionIsGeneratedFromTheTables) {
  std::string body =
      "The controller node (`replan_control/controller`, `replan_bringup/config/controller.yaml`) also reads "
      "`~robot` and `~frame_id`.\n\nLoop (ControlLoopConfig):\n\n";
  body += parameterMarkdown(ControlLoopConfig::parameterTable(), ControlLoopConfig());
  body += "\nNode (ControllerNodeParameters):\n\n";
  body += parameterMarkdown(ControllerNodeParameters::parameterTable(), ControllerNodeParameters());
  std::string why;
  EXPECT_TRUE(checkParameterDoc(REPLAN_PARAMETER_DOCS, "controller", body, &why)) << why;
}

TEST(ParameterDocs, LoopRangesComeFromTheTable) {
  ControlLoopConfig c;
  std::string error;
  EXPECT_TRUE(c.validate(&error)) << error;
  c.min_lead_cycles = 0;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("min_lead_cycles"), std::string::npos) << error;
  c = ControlLoopConfig();
  c.late_threshold_us = 2.0 * c.dt * 1e6;  // within its range, above one period
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("late_threshold_us"), std::string::npos) << error;
}
