// Cost of one physics step of the simulated hrp2c (1 kHz, the leg servos, foot contacts): standing and walking.
// Prints JSON with the median and p99 CPU time per step. Usage: bench_physics_step [seconds_per_case]
// [--weld-upper-body false]
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "replan_bullet_sim/simulated_world.h"
#include "replan_core/common/command_line.h"
#include "replan_core/common/logger.h"
#include "replan_core/gait/footstep_pattern.h"
#include "replan_core/gait/walking_pattern_generator.h"

using namespace replan;
using namespace replan::sim;

namespace {

double cpuNow() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

double percentileOf(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 5.0;
  CommandLine cl("bench_physics_step",
                 "Times one physics step of the simulated robot, standing and walking; prints JSON.");
  WorldOptions options;
  cl.positional("SECONDS", &seconds, "simulated seconds per case", false);
  cl.option("--weld-upper-body", &options.humanoid.weld_upper_body, "BOOL",
            "weld the joints that are not leg joints (false: a servo on each, as before the welds)");
  if (const int status = cl.run(argc, argv); status >= 0) return status;
  setMinLogLevel(LogLevel::kWarn);
  std::string error;
  auto robot = loadRobotShared("hrp2c", &error);
  GaitParameters params;
  if (!robot || !GaitParameters::forRobot(*robot, &params, &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  WalkingPatternGenerator gait(robot, params);
  RegularWalk rw;
  rw.steps = 40;
  LowerBodyTrajectory walk;
  if (gait.generate(gait.standingState(Pose2D()), regularWalk(Pose2D(), robot->config.feet_separation, rw), 0, &walk,
                    &error) != GaitStatus::kOk) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  std::printf(
      "{\"benchmark\": \"physics_step\", \"robot\": \"hrp2c\", \"time_step_s\": 0.001, \"weld_upper_body\": %s, "
      "\"cases\": [",
      options.humanoid.weld_upper_body ? "true" : "false");
  for (int c = 0; c < 2; ++c) {
    SimulatedWorld world;
    if (world.init(robot, options, &error) != WorldStatus::kOk) return 1;
    std::vector<double> step_us;
    const int64_t cycles = static_cast<int64_t>(seconds / 0.005);
    for (int64_t k = 0; k < cycles; ++k) {
      const LowerBodySample& s = walk.at(c == 0 ? 0 : std::min(k, walk.endIndex() - 1));
      Vector6d l, r;
      for (int i = 0; i < 6; ++i) {
        l[i] = s.q[i];
        r[i] = s.q[6 + i];
      }
      const Eigen::VectorXd q = robot->composeConfiguration(l, r);
      if (k == 0 && !world.humanoid().setState(s.base, q)) return 1;
      world.motors().setTargets(q, Eigen::VectorXd::Zero(q.size()));
      for (int i = 0; i < 5; ++i) {
        const double t0 = cpuNow();
        world.step();
        step_us.push_back(1e6 * (cpuNow() - t0));
      }
    }
    // The final base position to the last bit: two builds that compute the same physics print the same digits.
    const Eigen::Vector3d end = world.humanoid().basePose().translation();
    std::printf(
        "%s{\"case\": \"%s\", \"steps\": %zu, \"cpu_us_per_step\": {\"p50\": %.1f, \"p99\": %.1f, \"max\": %.1f}, "
        "\"final_base_position_m\": [%.17g, %.17g, %.17g]}",
        c ? ", " : "", c == 0 ? "standing" : "walking", step_us.size(), percentileOf(step_us, 0.5),
        percentileOf(step_us, 0.99), *std::max_element(step_us.begin(), step_us.end()), end.x(), end.y(), end.z());
  }
  std::printf("]}\n");
  return 0;
}
