// bench_gait: timing of the walking pattern generator, printed as JSON.
//
//   bench_gait [--runs 20] [--robot hrp2c]
//
// generate: an 11-step straight walk (10.6 s, 2120 samples, IK included) from standing.
// splice: a 6-step suffix spliced into that walk during its 4th swing (the planner's real-time case).
// Also the same two with the closed-form IK disabled (generic damped Newton only), and checkStep().
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "replan_core/common/command_line.h"
#include "replan_core/common/logger.h"
#include "replan_core/gait/footstep_pattern.h"
#include "replan_core/gait/walk_timeline.h"
#include "replan_core/gait/walking_pattern_generator.h"

using namespace replan;

namespace {

// Wall-clock and thread CPU time: on a shared machine the wall clock also counts the time other processes hold
// the core, the CPU time only this computation.
struct Stats {
  double median, min, max, cpu_median;
};

double cpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

template <typename F>
Stats measure(int runs, F&& f) {
  std::vector<double> ms, cpu;
  f();  // warm-up: page faults, caches
  for (int i = 0; i < runs; ++i) {
    const double c0 = cpuMs();
    const auto t0 = std::chrono::steady_clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    cpu.push_back(cpuMs() - c0);
  }
  return {median(ms), *std::min_element(ms.begin(), ms.end()), *std::max_element(ms.begin(), ms.end()), median(cpu)};
}

void print(const char* name, const Stats& s, const char* tail) {
  std::printf("  \"%s\": {\"median_ms\": %.3f, \"min_ms\": %.3f, \"max_ms\": %.3f, \"cpu_median_ms\": %.3f}%s\n", name,
              s.median, s.min, s.max, s.cpu_median, tail);
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 20;
  std::string robot_name = "hrp2c";
  bool only_generate = false;  // for profiling
  CommandLine cl("bench_gait", "Times the walking pattern generator; prints JSON.");
  cl.option("--runs", &runs, "N", "runs per measurement")
      .option("--robot", &robot_name, "NAME", "robot name")
      .flag("--only-generate", &only_generate, "time generate() alone (for profiling)");
  if (const int status = cl.run(argc, argv); status >= 0) return status;
  runs = std::max(1, runs);
  std::string error;
  setMinLogLevel(LogLevel::kWarn);
  const auto generator = loadWalkingPatternGenerator(robot_name, &error);
  if (!generator) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  const WalkingPatternGenerator& gen = *generator;
  const std::shared_ptr<const Robot>& robot = gen.sharedRobot();
  const GaitParameters& params = gen.parameters();
  const double sep = robot->config.feet_separation;
  const bool small = robot->config.feet_separation < 0.15;
  RegularWalk w;
  w.steps = 11;
  w.stride = small ? 0.08 : 0.2;
  w.apex_height = small ? 0.03 : 0.0;
  const std::vector<Footstep> steps = regularWalk(Pose2D(), sep, w);
  const WalkState start = gen.standingState(Pose2D());
  LowerBodyTrajectory walk;
  if (gen.generate(start, steps, 0, &walk, &error) != GaitStatus::kOk) {
    std::fprintf(stderr, "generate: %s\n", error.c_str());
    return 1;
  }
  const int64_t k0 = walk.timing[3].swing_begin + 40;
  const SpliceStance stance = spliceStance(walk, k0);
  RegularWalk more = w;
  more.steps = 6;
  more.stride = small ? 0.05 : 0.15;
  more.first = stance.next == Side::kLeft ? RegularWalk::First::kLeft : RegularWalk::First::kRight;
  const std::vector<Footstep> suffix = regularWalk(stance.centre, sep, more);
  LowerBodyTrajectory spliced;
  if (gen.splice(walk, k0, suffix, &spliced, &error) != GaitStatus::kOk) {
    std::fprintf(stderr, "splice: %s\n", error.c_str());
    return 1;
  }

  LowerBodyTrajectory out;
  if (only_generate) {
    print("generate", measure(runs, [&] { gen.generate(start, steps, 0, &out, &error); }), "");
    return 0;
  }
  const Stats gen_stats = measure(runs, [&] { gen.generate(start, steps, 0, &out, &error); });
  const Stats splice_stats = measure(runs, [&] { gen.splice(walk, k0, suffix, &out, &error); });
  const Stats check_stats = measure(runs, [&] { gen.checkStep(Side::kLeft, Pose2D(w.stride, sep, 0.1), 0.0, &error); });

  // The same with the generic IK only.
  GaitParameters generic_params = params;
  generic_params.closed_form_ik = false;
  const WalkingPatternGenerator generic(robot, generic_params);
  const Stats gen_generic = measure(runs, [&] { generic.generate(start, steps, 0, &out, &error); });
  const Stats splice_generic = measure(runs, [&] { generic.splice(walk, k0, suffix, &out, &error); });

  std::printf("{\n  \"robot\": \"%s\", \"runs\": %d,\n", robot->config.name.c_str(), runs);
  std::printf("  \"walk\": {\"steps\": %zu, \"samples\": %zu, \"duration_s\": %.2f},\n", steps.size(),
              walk.samples.size(), walk.samples.size() * walk.dt);
  std::printf("  \"splice\": {\"k0\": %lld, \"new_steps\": %zu, \"kept_steps\": %d, \"samples\": %zu},\n",
              static_cast<long long>(k0), suffix.size(), stance.kept_steps, spliced.samples.size());
  print("generate", gen_stats, ",");
  print("splice_6_steps", splice_stats, ",");
  print("check_step", check_stats, ",");
  print("generate_generic_ik", gen_generic, ",");
  print("splice_6_steps_generic_ik", splice_generic, ",");
  std::printf("  \"us_per_sample\": {\"generate\": %.3f, \"generate_generic_ik\": %.3f},\n",
              1000.0 * gen_stats.median / walk.samples.size(), 1000.0 * gen_generic.median / walk.samples.size());
  std::printf("  \"targets\": {\"generate_ms\": 25, \"splice_ms\": 10, \"generate_ok\": %s, \"splice_ok\": %s},\n",
              gen_stats.median <= 25.0 ? "true" : "false", splice_stats.median <= 10.0 ? "true" : "false");
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) < 0) load[0] = -1;
  std::printf("  \"load_average_1min\": %.2f\n}\n", load[0]);
  return 0;
}
