// docs/PARAMETERS.md's planner section is what the planner node's tables generate. Regenerate it with
//   REPLAN_WRITE_PARAMETER_DOCS=1 catkin_ws/devel/lib/replan_planner/test_planner_parameter_docs
#include <gtest/gtest.h>

#include "replan_core/common/parameter_docs.h"
#include "replan_core/environment/obstacle_motion.h"
#include "replan_core/planner/planner_parameters.h"
#include "replan_core/replanner/measured_stance.h"
#include "replan_core/replanner/replanner.h"
#include "replan_planner/planner_node_parameters.h"

using namespace replan;

TEST(ParameterDocs, ThePlannerSectionIsGeneratedFromTheTables) {
  std::string body =
      "The planner node (`replan_planner/planner`, `replan_bringup/config/planner.yaml`) also reads `~robot`, "
      "`~cache_dir`, `~frame_id`, `~floor_bounds` [xmin, ymin, xmax, ymax] (m) and `~start` [x, y, yaw].\n\n"
      "Node (PlannerNodeParameters):\n\n";
  body += parameterMarkdown(PlannerNodeParameters::parameterTable(), PlannerNodeParameters());
  body += "\nFootstep planner (replan_core PlannerParameters):\n\n";
  body += parameterMarkdown(PlannerParameters::parameterTable(), PlannerParameters());
  body += "\nReplanner (replan_core ReplannerParameters):\n\n";
  body += parameterMarkdown(ReplannerParameters::parameterTable(), ReplannerParameters());
  body += "\nMeasured stance (replan_core MeasuredStanceParameters, read as `~measured_<name>`):\n\n";
  body += parameterMarkdown(MeasuredStanceParameters::parameterTable(), MeasuredStanceParameters(), "measured_");
  body += "\nObstacle motion estimates (replan_core ObstacleMotionParameters, read as `~motion_<name>`):\n\n";
  body += parameterMarkdown(ObstacleMotionParameters::parameterTable(), ObstacleMotionParameters(), "motion_");
  std::string why;
  EXPECT_TRUE(checkParameterDoc(REPLAN_PARAMETER_DOCS, "planner", body, &why)) << why;
}

TEST(ParameterDocs, TheTablesCheckTheirRanges) {
  static const PlannerNodeParameters p;  // static: GCC 12 takes a local one for uninitialized inside std::visit
  for (const auto& e : PlannerNodeParameters::parameterTable()) {
    if (e.isFlag()) continue;
    EXPECT_TRUE(e.range.contains(e.value(p))) << e.name << ": the default is outside its range";
  }
  ReplannerParameters r;
  std::string error;
  r.max_budget = 0.005;  // (0, 60] in validate() and [0.01, 60] in the node before one table: the stricter
  EXPECT_FALSE(r.validate(&error));
  EXPECT_NE(error.find("'max_budget' = 0.005 out of range [0.01, 60] s"), std::string::npos) << error;
}
