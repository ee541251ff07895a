// A robot smaller than the one the action set's defaults were written for: the precompute keeps what its legs walk
// and drops the rest, instead of failing whole (mini_biped: legs about half of hrp2c's).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>

#include "replan_core/gait/walking_pattern_generator.h"
#include "replan_core/model/robot_config.h"
#include "replan_core/swept_volume/swept_volume_builder.h"

using namespace replan;

namespace {

struct Build {
  SweptVolumeStatus status = SweptVolumeStatus::kBadParameters;
  SweptVolumeSet set;
  BuildReport report;
  std::string error;
};

/// mini_biped's default action set (scaled from hrp2c's by its feet separation, apexes included), on a coarse grid
/// and without the crossing family so that the build takes seconds; `edit` changes it further.
Build buildMiniBiped(const std::function<void(ActionSetParameters*)>& edit) {
  Build b;
  const auto robot = loadRobotShared("mini_biped", &b.error);
  GaitParameters gait;
  if (!robot || !GaitParameters::forRobot(*robot, &gait, &b.error)) return b;
  auto bodies = std::make_shared<RobotBodies>();
  if (!RobotBodies::fromRobot(robot, bodies.get(), &b.error)) return b;
  ActionSetParameters ap = ActionSetParameters::forRobot(robot->config);
  ap.crossing = false;
  ap.x_step = 0.5 * (ap.x_max - ap.x_min);
  ap.y_step = ap.y_max - ap.y_min;
  ap.yaw_step = 0.5 * (ap.yaw_max - ap.yaw_min);
  edit(&ap);
  SweptVolumeParameters sp;
  sp.threads = 2;
  const std::string cache = ::testing::TempDir() + "/replan_sv_reach_cache";
  std::filesystem::remove_all(cache);  // built here, not loaded: the report is the build's
  const auto generator = std::make_shared<WalkingPatternGenerator>(robot, gait);
  b.status =
      loadOrBuildSweptVolumes(bodies, gait, ap, motionSourceFor(generator), sp,
                              ::testing::TempDir() + "/replan_sv_reach_cache", nullptr, &b.set, &b.report, &b.error);
  return b;
}

}  // namespace

// The highest of the scaled apex levels (0.16 m) is beyond mini_biped's legs even for a step in place: the corner
// contexts use the highest level the legs walk, and the actions they cannot walk are dropped.
TEST(SweptVolumeReach, ApexLevelsBeyondTheLegsAreDroppedNotFatal) {
  const Build b = buildMiniBiped([](ActionSetParameters*) {});
  ASSERT_EQ(b.status, SweptVolumeStatus::kOk) << b.error;
  EXPECT_GT(b.set.actions().size(), 0u);
  EXPECT_LT(b.report.kept_actions, b.report.candidate_actions);
  EXPECT_TRUE(b.report.range_fit.empty()) << b.report.range_fit;
}

// A grid reaching far beyond the legs backwards: the 40 poses furthest back, the candidates for the backward
// octants' corner contexts, are all out of reach, so the ranges are pulled in at those ends until the gait walks
// one, and the set is built over what is left.
TEST(SweptVolumeReach, RangesBeyondTheLegsArePulledIn) {
  const Build b = buildMiniBiped([](ActionSetParameters* ap) {
    ap->x_min = -0.70;  // a row of steps straight back, 1 cm apart: the 40 furthest are 0.31 m back and more
    ap->x_max = 0.0;
    ap->x_step = 0.01;
    ap->y_step = 1.0;
    ap->yaw_min = ap->yaw_max = 0.0;
    ap->apex_levels = {ap->apex_levels.front()};
  });
  ASSERT_EQ(b.status, SweptVolumeStatus::kOk) << b.error;
  ASSERT_FALSE(b.report.range_fit.empty());
  EXPECT_NE(b.report.range_fit.find("octant"), std::string::npos) << b.report.range_fit;
  double x_min = 1.0;
  for (const Pose2D& p : b.set.actions().poses()) x_min = std::min(x_min, p.x);
  EXPECT_GT(x_min, -0.30);
  EXPECT_LT(x_min, 0.0);  // backward steps are kept, those the legs reach
}
