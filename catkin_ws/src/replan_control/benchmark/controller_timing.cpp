// Timing of the 200 Hz loop under load: the real ControlLoop (hrp2c, trajectories spliced every 100 ms,
// commands drained by a consumer thread as the ROS publisher would) while CPU hogs keep every core busy.
// Prints one JSON object. Usage:
//   bench_controller_timing [--duration S=600] [--hogs N=#cores] [--hogs-in-process false] [--priority P=80]
//                           [--cpu C=1] [--reference true] [--robot hrp2c]
// Exit status 0 when no cycle woke more than 2.5 ms late. "late_cycles_without_reference_stall" counts the late
// cycles during which an idle reference sleeper on the same CPU was not stalled too (the loop's own share).
// The hogs run in a child process (bench_controller_timing --hog-only true) unless --hogs-in-process true.
#include <signal.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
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

/// Steal time of all CPUs (ms): the time the hypervisor ran something else while this VM wanted to run.
double stealMs() {
  std::FILE* f = std::fopen("/proc/stat", "r");
  if (!f) return 0.0;
  unsigned long long user, nice, system, idle, iowait, irq, softirq, steal = 0;
  const int n = std::fscanf(f, "cpu %llu %llu %llu %llu %llu %llu %llu %llu", &user, &nice, &system, &idle, &iowait,
                            &irq, &softirq, &steal);
  std::fclose(f);
  return n == 8 ? 1000.0 * static_cast<double>(steal) / static_cast<double>(sysconf(_SC_CLK_TCK)) : 0.0;
}

int64_t monotonicNs() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

/// A reference that does nothing but sleep to absolute 1 ms deadlines on the loop's CPU, one SCHED_FIFO priority
/// above it (like cyclictest), so the loop's own work cannot delay it. When it is stalled at the same time as the
/// loop, the stall came from the platform (hypervisor, host), not from the loop.
struct ReferenceSleeper {
  static constexpr int kEvents = 65536;
  std::array<std::pair<int64_t, int64_t>, kEvents> stalls{};  ///< (deadline ns, lateness ns) above 0.5 ms
  std::atomic<int> count{0};
  std::atomic<bool> quit{false};
  std::atomic<bool> realtime{false};

  void run(int cpu, int priority, int64_t period_ns) {
    RealtimeSetup setup;
    pinToCpu(cpu, &setup);
    setRealtimePriority(priority, &setup);
    realtime = setup.realtime_scheduling;
    int64_t deadline = monotonicNs();
    while (!quit.load(std::memory_order_relaxed)) {
      deadline += period_ns;
      const timespec wake{static_cast<time_t>(deadline / 1000000000), static_cast<long>(deadline % 1000000000)};
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR) {
      }
      const int64_t late = monotonicNs() - deadline;
      const int i = count.load(std::memory_order_relaxed);
      if (late > 500000 && i < kEvents) {
        stalls[static_cast<size_t>(i)] = {deadline, late};
        count.store(i + 1, std::memory_order_release);
      }
    }
  }
  /// True when a reference stall overlaps [at, at + lateness].
  bool overlaps(int64_t at, int64_t lateness) const {
    const int n = count.load(std::memory_order_acquire);
    for (int i = 0; i < n; ++i) {
      const auto& r = stalls[static_cast<size_t>(i)];
      if (r.first <= at + lateness && r.first + r.second >= at) return true;
    }
    return false;
  }
};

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
  const bool reference = arg(argc, argv, "--reference", "true") == "true";
  // With the reference, both run on one CPU so that a stall of that CPU shows in both.
  config.cpu = std::atoi(arg(argc, argv, "--cpu", reference ? "1" : "-1").c_str());
  if (reference && config.cpu < 0) config.cpu = 0;
  const bool hogs_in_process = arg(argc, argv, "--hogs-in-process", "false") == "true";
  std::string error;
  if (arg(argc, argv, "--hog-only", "false") == "true") {
    // Load generator alone (a separate process, so the controller process's mlockall does not cover it).
    std::atomic<bool> quit{false};
    std::vector<std::thread> threads;
    for (int i = 0; i < hogs; ++i) threads.emplace_back(hog, &quit, 17u + static_cast<unsigned>(i));
    std::this_thread::sleep_for(std::chrono::duration<double>(duration));
    quit = true;
    for (auto& t : threads) t.join();
    return 0;
  }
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

  // The load: by default a child process (like the planner and simulator, which are other processes).
  std::atomic<bool> quit_hogs{false};
  std::vector<std::thread> hog_threads;
  pid_t hog_pid = -1;
  if (hogs_in_process) {
    for (int i = 0; i < hogs; ++i) hog_threads.emplace_back(hog, &quit_hogs, 17u + static_cast<unsigned>(i));
  } else if (hogs > 0) {
    hog_pid = fork();
    if (hog_pid == 0) {
      const std::string n = std::to_string(hogs), d = std::to_string(duration + 30.0);
      execl("/proc/self/exe", argv[0], "--hog-only", "true", "--hogs", n.c_str(), "--duration", d.c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
  }

  ReferenceSleeper sleeper;
  std::thread reference_thread;
  if (reference)
    reference_thread =
        std::thread([&] { sleeper.run(config.cpu, std::min(config.realtime_priority + 1, 99), 1000000); });
  const RealtimeSetup rt = loop.start();
  loop.requestStart();
  while (loop.status().mode == ControlMode::kIdle) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  // The command thread: a 2 s motion ending at rest, re-spliced every 100 ms, as a replanning planner would.
  const auto begin = std::chrono::steady_clock::now();
  uint32_t id = 0;
  uint64_t rejected = 0;
  const int64_t begin_ns = monotonicNs();
  std::vector<std::pair<int64_t, double>> steal_samples;  // (monotonic ns, cumulative steal ms)
  steal_samples.reserve(static_cast<size_t>(duration * 10.0) + 16);
  steal_samples.emplace_back(begin_ns, stealMs());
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
    steal_samples.emplace_back(monotonicNs(), stealMs());
  }
  loop.shutdown();
  sleeper.quit = true;
  if (reference_thread.joinable()) reference_thread.join();
  quit_hogs = true;
  for (auto& t : hog_threads) t.join();
  if (hog_pid > 0) {
    kill(hog_pid, SIGTERM);
    waitpid(hog_pid, nullptr, 0);
  }

  const LatenessSnapshot s = loop.statistics().snapshot();
  const ControlLoopStatus st = loop.status();
  // Steal time around each late cycle (the 100 ms sampling interval holding it, and its neighbours).
  std::string events = "[";
  uint64_t unexplained = 0;
  for (size_t e = 0; e < s.late_events.size(); ++e) {
    const int64_t at = s.late_events[e].first;
    double steal_near = 0.0;
    for (size_t i = 1; i < steal_samples.size(); ++i) {
      if (steal_samples[i].first >= at - 200000000 && steal_samples[i - 1].first <= at + 200000000)
        steal_near += steal_samples[i].second - steal_samples[i - 1].second;
    }
    char item[160];
    const bool platform = reference && sleeper.overlaps(at, s.late_events[e].second);
    if (!platform) ++unexplained;
    std::snprintf(item, sizeof(item),
                  "%s{\"t_s\": %.3f, \"lateness_us\": %.0f, \"steal_ms_within_0_3s\": %.0f, "
                  "\"reference_stalled\": %s}",
                  e ? ", " : "", static_cast<double>(at - begin_ns) * 1e-9,
                  static_cast<double>(s.late_events[e].second) * 1e-3, steal_near, platform ? "true" : "false");
    events += item;
  }
  events += "]";
  // Late cycles beyond the recorded events cannot be attributed: count them as unexplained.
  if (s.late_cycles > s.late_events.size()) unexplained += s.late_cycles - s.late_events.size();
  const int reference_stalls = sleeper.count.load();
  const double steal_total = steal_samples.back().second - steal_samples.front().second;
  utsname u{};
  uname(&u);
  std::printf(
      "{\"benchmark\": \"controller_timing\", \"robot\": \"%s\", \"duration_s\": %.1f, \"period_ms\": %.1f, "
      "\"hog_threads\": %d, \"hogs_in_process\": %s, \"cores\": %u, \"kernel\": \"%s\", \"sched_fifo\": %s, "
      "\"mlockall\": %s, "
      "\"cycles\": %llu, \"late_cycles_over_2_5ms\": %llu, \"overruns\": %llu, "
      "\"lateness_us\": {\"p50\": %.0f, \"p99\": %.0f, \"p999\": %.0f, \"max\": %.1f, \"mean\": %.1f}, "
      "\"histogram_bin_us\": %.0f, \"trajectories_applied\": %llu, \"trajectories_refused\": %llu, "
      "\"submits_rejected\": %llu, \"commands_dropped\": %llu, \"steal_ms\": %.0f, "
      "\"reference\": %s, \"reference_stalls_over_0_5ms\": %d, \"late_cycles_without_reference_stall\": %llu, "
      "\"cpu\": %d, \"late_events\": %s}\n",
      robot_name.c_str(), duration, config.dt * 1e3, hogs, hogs_in_process ? "true" : "false",
      std::thread::hardware_concurrency(), u.release, rt.realtime_scheduling ? "true" : "false",
      rt.memory_locked ? "true" : "false", static_cast<unsigned long long>(s.cycles),
      static_cast<unsigned long long>(s.late_cycles), static_cast<unsigned long long>(s.overruns), s.p50_us, s.p99_us,
      s.p999_us, s.max_us, s.mean_us, s.histogram_bin_us, static_cast<unsigned long long>(st.trajectories_applied),
      static_cast<unsigned long long>(st.trajectories_refused), static_cast<unsigned long long>(rejected),
      static_cast<unsigned long long>(interface.dropped()), steal_total, reference ? "true" : "false", reference_stalls,
      static_cast<unsigned long long>(unexplained), config.cpu, events.c_str());
  return s.late_cycles == 0 ? 0 : 1;
}
