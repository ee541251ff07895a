// docs/PARAMETERS.md's server section is what the server's tables generate. Regenerate it with
//   REPLAN_WRITE_PARAMETER_DOCS=1 catkin_ws/devel/lib/replan_server/test_server_parameter_docs
#include <gtest/gtest.h>

#include "replan_core/common/parameter_docs.h"
#include "replan_server/server_node_parameters.h"
#include "replan_server/trajectory_validator.h"

using namespace replan;
using namespace replan::server;

TEST(ParameterDocs, TheServerSectionIsGeneratedFromTheTables) {
  std::string body =
      "The server node (`replan_server/server`, `replan_bringup/config/server.yaml`) also reads `~robot` and "
      "`~frame_id`.\n\nValidator (ValidatorConfig):\n\n";
  body += parameterMarkdown(ValidatorConfig::parameterTable(), ValidatorConfig());
  body += "\nNode (ServerNodeParameters):\n\n";
  body += parameterMarkdown(ServerNodeParameters::parameterTable(), ServerNodeParameters());
  std::string why;
  EXPECT_TRUE(checkParameterDoc(REPLAN_PARAMETER_DOCS, "server", body, &why)) << why;
}

TEST(ParameterDocs, ValidatorRangesComeFromTheTable) {
  ValidatorConfig c;
  std::string error;
  EXPECT_TRUE(c.validate(&error)) << error;
  c.rest_samples = 1;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("rest_samples"), std::string::npos) << error;
  c = ValidatorConfig();
  c.rest_base_continuity_tolerance = 0.5 * c.base_continuity_tolerance;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("rest_base_continuity_tolerance"), std::string::npos) << error;
}
