// Timing of the 200 Hz loop under load: the real ControlLoop (hrp2c, trajectories spliced every 100 ms,
// commands drained by a consumer thread as the ROS publisher would) while CPU hogs keep every core busy.
// Prints one JSON object. Usage:
//   bench_controller_timing [--duration S=600] [--hogs N=#cores] [--priority P=80] [--cpu C=-1] [--robot hrp2c]
#include <sys/utsname.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "replan_control/control_loop.h"
#include "replan_control/spsc_ring.h"
#include "replan_control/standing_posture.h"

using namespace replan;
using namespace replan::control;

namespace {

/// Hands commands to a consumer thread through the same kind of ring the ROS interface uses.
class DrainedRobot : public RobotInterface {
 public:
  DrainedRobot() : consumer_([this] { drain(); }) {}
  ~DrainedRobot() override {
    quit_ = true;
    consumer_.join();
  }
  void write(const JointCommandData& c) override {
    if (!ring_.push(c)) dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  uint64_t dropped() const { return dropped_.load(); }

 private:
  void drain() {
    JointCommandData c;
    double sink = 0.0;
    while (!quit_) {
      while (ring_.pop(&c)) sink += c.position[0];
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (sink == 12345.678) std::fprintf(stderr, " ");
  }
  SpscRing<JointCommandData, 128> ring_;
  std::atomic<bool> quit_{false};
  std::atomic<uint64_t> dropped_{0};
  std::thread consumer_;
};

/// Burns a core with arithmetic and allocator/memory traffic, like a planner would.
void hog(std::atomic<bool>* quit, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::vector<double>> blocks;
  double x = 1.0;
  while (!quit->load(std::memory_order_relaxed)) {
    for (int i = 0; i < 20000; ++i) x = std::sqrt(x + static_cast<double>(i)) * 1.0000001;
    blocks.emplace_back(1000 + rng() % 100000, x);
    if (blocks.size() > 64) blocks.erase(blocks.begin());
  }
  if (x == -1.0) std::fprintf(stderr, " ");
}

std::string arg(int argc, char** argv, const char* name, const std::string& fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return argv[i + 1];
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  const double duration = std::atof(arg(argc, argv, "--duration", "600").c_str());
  const int hogs = std::atoi(arg(argc, argv, "--hogs", std::to_string(std::thread::hardware_concurrency())).c_str());
  const std::string robot_name = arg(argc, argv, "--robot", "hrp2c");
  ControlLoopConfig config;
  config.realtime_priority = std::atoi(arg(argc, argv, "--priority", "80").c_str());
  config.cpu = std::atoi(arg(argc, argv, "--cpu", "-1").c_str());
  std::string error;
  if (!(duration > 0.0) || hogs < 0 || !config.validate(&error)) {
    std::fprintf(stderr, "bad arguments %s\n", error.c_str());
    return 2;
  }
  setMinLogLevel(LogLevel::kError);  // keep stdout pure JSON
  auto robot = loadRobotShared(robot_name, &error);
  ControlSample standing;
  if (!robot || !standingSample(*robot, Pose2D(), &standing, &error)) {
    std::fprintf(stderr, "robot %s: %s\n", robot_name.c_str(), error.c_str());
    return 2;
  }
  DrainedRobot interface;
  ControlLoop loop(*robot, config, &interface, nullptr);
  loop.setInitialPosture(standing);

  std::atomic<bool> quit_hogs{false};
  std::vector<std::thread> hog_threads;
  for (int i = 0; i < hogs; ++i) hog_threads.emplace_back(hog, &quit_hogs, 17u + static_cast<unsigned>(i));

  const RealtimeSetup rt = loop.start();
  loop.requestStart();
  while (loop.status().mode == ControlMode::kIdle) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  // The command thread: a 2 s motion ending at rest, re-spliced every 100 ms, as a replanning planner would.
  const auto begin = std::chrono::steady_clock::now();
  uint32_t id = 0;
  uint64_t rejected = 0;
  std::vector<ControlSample> samples(400, standing);
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count() < duration) {
    const int64_t k0 = loop.status().cycle + 10;
    for (size_t i = 0; i < samples.size(); ++i) {
      const double phase = 0.5 * (1.0 - std::cos(2.0 * M_PI * static_cast<double>(i) / (samples.size() - 1)));
      samples[i] = standing;
      for (int j = 0; j < kLegJoints; ++j) samples[i].q[j] += 0.02 * phase * ((id % 2) ? 1.0 : -1.0);
    }
    if (loop.submit(k0, samples, ++id, &error) != SubmitStatus::kAccepted) ++rejected;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    loop.collect();
  }
  loop.shutdown();
  quit_hogs = true;
  for (auto& t : hog_threads) t.join();

  const LatenessSnapshot s = loop.statistics().snapshot();
  const ControlLoopStatus st = loop.status();
  utsname u{};
  uname(&u);
  std::printf(
      "{\"benchmark\": \"controller_timing\", \"robot\": \"%s\", \"duration_s\": %.1f, \"period_ms\": %.1f, "
      "\"hog_threads\": %d, \"cores\": %u, \"kernel\": \"%s\", \"sched_fifo\": %s, \"mlockall\": %s, "
      "\"cycles\": %llu, \"late_cycles_over_2_5ms\": %llu, \"overruns\": %llu, "
      "\"lateness_us\": {\"p50\": %.0f, \"p99\": %.0f, \"p999\": %.0f, \"max\": %.1f, \"mean\": %.1f}, "
      "\"histogram_bin_us\": %.0f, \"trajectories_applied\": %llu, \"trajectories_refused\": %llu, "
      "\"submits_rejected\": %llu, \"commands_dropped\": %llu}\n",
      robot_name.c_str(), duration, config.dt * 1e3, hogs, std::thread::hardware_concurrency(), u.release,
      rt.realtime_scheduling ? "true" : "false", rt.memory_locked ? "true" : "false",
      static_cast<unsigned long long>(s.cycles), static_cast<unsigned long long>(s.late_cycles),
      static_cast<unsigned long long>(s.overruns), s.p50_us, s.p99_us, s.p999_us, s.max_us, s.mean_us,
      s.histogram_bin_us, static_cast<unsigned long long>(st.trajectories_applied),
      static_cast<unsigned long long>(st.trajectories_refused), static_cast<unsigned long long>(rejected),
      static_cast<unsigned long long>(interface.dropped()));
  return s.late_cycles == 0 ? 0 : 1;
}
