// replan_gait_reach: scans the walking pattern generator's checkStep() for the longest forward step at each swing
// apex, the bound the action-set builder and the planner derive from it. Prints JSON.
//
//   replan_gait_reach [--robot hrp2c] [--apex 0.05,0.10,0.15,0.20,0.25] [--resolution 0.005]
//
// Per apex: the longest forward step (landing x in the stance frame, at the feet separation) such that every
// shorter one from 0.10 m on is accepted, for a swing foot starting beside the stance foot ("from_beside") and one
// starting as far behind it as it lands ahead ("from_behind", the middle of a walk), with the first refusal's reason.
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "replan_core/common/command_line.h"
#include "replan_core/common/json.h"
#include "replan_core/gait/walking_pattern_generator.h"

using namespace replan;

namespace {

// Longest landing x in [lo, hi] reached by a contiguous run of accepted steps from lo; why = the first refusal.
double scan(const WalkingPatternGenerator& gen, double apex, bool behind, double lo, double hi, double res,
            std::string* why) {
  const double sep = gen.robot().config.feet_separation;
  double best = 0.0;
  why->clear();
  for (double x = lo; x <= hi + 1e-9; x += res) {
    std::string error;
    const Pose2D start(behind ? -x : 0.0, sep, 0.0);
    const GaitStatus s = gen.checkStep(Side::kLeft, start, Pose2D(x, sep, 0.0), apex, &error);
    if (s != GaitStatus::kOk) {
      *why = error;
      break;
    }
    best = x;
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::string robot_name = "hrp2c";
  std::vector<double> apexes = {0.05, 0.10, 0.15, 0.20, 0.25};
  double res = 0.005;
  CommandLine cl("replan_gait_reach", "Prints, per apex height, how far the gait reaches forward (JSON).");
  cl.option("--robot", &robot_name, "NAME", "robot name")
      .option("--apex", &apexes, "A,B,..", "apex heights, m")
      .option("--resolution", &res, "M", "resolution of the reach scan");
  if (const int status = cl.run(argc, argv); status >= 0) return status;
  std::string error;
  const auto generator = loadWalkingPatternGenerator(robot_name, &error);
  if (!generator) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  const WalkingPatternGenerator& gen = *generator;
  const std::shared_ptr<const Robot>& robot = gen.sharedRobot();
  std::printf("{\"robot\": \"%s\", \"sole_length\": %.3f, \"resolution\": %.3f, \"reach\": [\n", robot_name.c_str(),
              robot->config.sole_length, res);
  for (size_t i = 0; i < apexes.size(); ++i) {
    std::string why_beside, why_behind;
    const double beside = scan(gen, apexes[i], false, 0.10, 0.70, res, &why_beside);
    const double behind = scan(gen, apexes[i], true, 0.10, 0.70, res, &why_behind);
    std::printf(
        "  {\"apex\": %.3f, \"from_beside\": %.3f, \"from_behind\": %.3f, \"gap_from_beside\": %.3f,\n"
        "   \"beside_limit\": %s,\n   \"behind_limit\": %s}%s\n",
        apexes[i], beside, behind, beside - robot->config.sole_length, jsonString(why_beside).c_str(),
        jsonString(why_behind).c_str(), i + 1 < apexes.size() ? "," : "");
  }
  std::printf("]}\n");
  return 0;
}
