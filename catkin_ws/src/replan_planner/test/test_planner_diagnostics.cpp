// The planner's diagnostic status: OK while walking, WARN with the count and the last reason once a committed step
// was lost, WARN with the status' message while the goal is failed; every counter as a value.
#include <gtest/gtest.h>

#include <map>

#include "replan_planner/planner_diagnostics.h"

using namespace replan;
using diagnostic_msgs::DiagnosticStatus;

namespace {

std::map<std::string, std::string> values(const DiagnosticStatus& d) {
  std::map<std::string, std::string> out;
  for (const auto& kv : d.values) out[kv.key] = kv.value;
  return out;
}

replan_msgs::PlannerStatus walking() {
  replan_msgs::PlannerStatus s;
  s.state = replan_msgs::PlannerStatus::STATE_EXECUTING;
  s.plan_id = 12;
  s.replans = 40;
  s.committed_saved = 3;
  s.change_step = -1;
  s.rejected_inputs = 2;
  return s;
}

}  // namespace

TEST(PlannerDiagnostic, WalkingIsOkWithItsCounters) {
  const DiagnosticStatus d = plannerDiagnostic(walking(), "hrp2c", "");
  EXPECT_EQ(d.level, DiagnosticStatus::OK);
  EXPECT_EQ(d.name, "replan_planner: replanning");
  EXPECT_EQ(d.hardware_id, "hrp2c");
  EXPECT_EQ(d.message, "executing");
  auto v = values(d);
  EXPECT_EQ(v["state"], "executing");
  EXPECT_EQ(v["trajectory"], "12");
  EXPECT_EQ(v["committed steps saved"], "3");
  EXPECT_EQ(v["committed steps lost"], "0");
  EXPECT_EQ(v["last change"], "none yet");
  EXPECT_EQ(v["rejected inputs"], "2");
}

TEST(PlannerDiagnostic, ALostCommittedStepWarnsWithTheLastReason) {
  replan_msgs::PlannerStatus s = walking();
  s.committed_lost = 2;
  s.change_step = 4;
  s.change = replan_msgs::PlannerStatus::CHANGE_NONE;
  s.change_refused = "new way on: no plan within the reaction budget; step back: 64 of 89 landings checked, 0 free";
  const DiagnosticStatus d =
      plannerDiagnostic(s, "hrp2c", "committed step 4 now in the way of a moving obstacle: too late to change");
  EXPECT_EQ(d.level, DiagnosticStatus::WARN);
  EXPECT_EQ(d.message,
            "2 committed steps lost; last: committed step 4 now in the way of a moving obstacle: too late to change");
  auto v = values(d);
  EXPECT_EQ(v["committed steps lost"], "2");
  EXPECT_EQ(v["last change: step"], "4");
  EXPECT_EQ(v["last change"], "no change");
  EXPECT_EQ(v["last change: refused"], s.change_refused);
}

TEST(PlannerDiagnostic, AFailedGoalWarnsWithTheStatusMessage) {
  replan_msgs::PlannerStatus s = walking();
  s.state = replan_msgs::PlannerStatus::STATE_FAILED;
  s.message = "goal stance invalid: in collision";
  s.change_step = 2;
  s.change = replan_msgs::PlannerStatus::CHANGE_STEP_BACK;
  const DiagnosticStatus d = plannerDiagnostic(s, "jvrc1", "");
  EXPECT_EQ(d.level, DiagnosticStatus::WARN);
  EXPECT_EQ(d.message, "failed: goal stance invalid: in collision");
  EXPECT_EQ(values(d)["last change"], "step back");
}
