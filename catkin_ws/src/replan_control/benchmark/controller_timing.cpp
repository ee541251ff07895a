// Timing of the 200 Hz loop under load: the real ControlLoop (hrp2c, trajectories spliced every 100 ms,
// commands drained by a consumer thread as the ROS publisher would) while CPU hogs keep every core busy.
// Prints one JSON object. Usage:
//   bench_controller_timing [--duration S=600] [--hogs N=#cores] [--hogs-in-process false] [--priority P=80]
//                           [--cpu C=1] [--reference true] [--robot hrp2c] [--load-cpu C=-1] [--load CMD]...
// --load CMD (repeatable) runs the shell command CMD over and over in the load process, e.g. the planner and
// physics benchmarks, so the load is the real planner and simulator; --load-cpu pins the whole load (hogs and
// commands) to one CPU, "the other core" of the issue, instead of letting it spread over both.
// Exit status 0 when no cycle woke more than 2.5 ms late. "late_cycles_without_reference_stall" counts the late
// cycles during which an idle reference sleeper on the same CPU was not stalled too (the loop's own share).
// The hogs run in a child process (bench_controller_timing --hog-only true) unless --hogs-in-process true.
#include <sched.h>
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
#include "replan_core/common/command_line.h"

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

volatile sig_atomic_t g_stop_load = 0;

/// Pins the calling process or thread to `cpu` (no-op for a negative cpu).
void pinSelf(int cpu) {
  if (cpu < 0) return;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  sched_setaffinity(0, sizeof(set), &set);
}

/// Runs `command` through /bin/sh (pinned to `cpu`) again and again until `quit`, output discarded. Counts the runs
/// and stops at the first failing one, so that a broken command is reported instead of spinning fork().
void repeatCommand(const std::string& command, int cpu, const std::atomic<bool>* quit, std::atomic<int>* runs,
                   std::atomic<int>* failures) {
  while (!quit->load()) {
    const pid_t pid = fork();
    if (pid == 0) {
      setpgid(0, 0);  // its own group, so that the shell and everything it started can be killed together
      pinSelf(cpu);
      if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr)) _exit(126);
      execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    if (pid < 0) return;
    int status = 0;
    while (waitpid(pid, &status, WNOHANG) == 0) {
      if (quit->load()) {
        kill(-pid, SIGKILL);
        waitpid(pid, &status, 0);
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    runs->fetch_add(1);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      failures->fetch_add(1);
      return;
    }
  }
}

std::string jsonEscape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  double duration = 600.0;
  int hogs = static_cast<int>(std::thread::hardware_concurrency());
  std::string robot_name = "hrp2c";
  ControlLoopConfig config;
  config.realtime_priority = 80;
  bool reference = true, hogs_in_process = false, hog_only = false;
  int cpu = -1;
  int load_cpu = -1;
  std::vector<std::string> load_commands;
  CommandLine cl("bench_controller_timing", "Times the 200 Hz control loop under load; prints JSON.");
  cl.option("--duration", &duration, "S", "measured time, s")
      .option("--hogs", &hogs, "N", "CPU hog threads (default the number of cores)")
      .option("--hogs-in-process", &hogs_in_process, "true|false", "hogs in this process, not a child")
      .option("--priority", &config.realtime_priority, "P", "real-time priority of the loop")
      .option("--cpu", &cpu, "C", "CPU of the loop, -1: any (default 1 with the reference, else -1)")
      .option("--reference", &reference, "true|false", "an idle reference sleeper on the loop's CPU")
      .option("--robot", &robot_name, "NAME", "robot name")
      .option("--load-cpu", &load_cpu, "C", "CPU of the whole load (-1: any)")
      .repeated("--load", &load_commands, "CMD", "shell command run over and over in the load process")
      .option("--hog-only", &hog_only, "true|false", "be the load process (internal)");
  if (const int status = cl.run(argc, argv); status >= 0) return status;
  // With the reference, both run on one CPU so that a stall of that CPU shows in both.
  config.cpu = cl.given("--cpu") ? cpu : (reference ? 1 : -1);
  if (reference && config.cpu < 0) config.cpu = 0;
  std::string error;
  if (hog_only) {
    // Load generator alone: a separate process, so that neither the controller process's mlockall nor its fork()s
    // (which would stall every thread of a locked process while the page tables are copied) affect the loop.
    pinSelf(load_cpu);
    signal(SIGTERM, [](int) { g_stop_load = 1; });
    std::atomic<bool> quit{false};
    std::atomic<int> runs{0}, failures{0};
    std::vector<std::thread> threads;
    for (int i = 0; i < hogs; ++i) threads.emplace_back(hog, &quit, 17u + static_cast<unsigned>(i));
    for (const std::string& command : load_commands)
      threads.emplace_back(repeatCommand, command, load_cpu, &quit, &runs, &failures);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration);
    while (!g_stop_load && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    quit = true;
    for (auto& t : threads) t.join();
    std::printf("%d %d\n", runs.load(), failures.load());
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
  int load_pipe[2] = {-1, -1};
  if (hogs_in_process) {
    for (int i = 0; i < hogs; ++i) hog_threads.emplace_back(hog, &quit_hogs, 17u + static_cast<unsigned>(i));
  } else if (hogs > 0 || !load_commands.empty()) {
    if (pipe(load_pipe) != 0) load_pipe[0] = load_pipe[1] = -1;
    hog_pid = fork();
    if (hog_pid == 0) {
      if (load_pipe[1] >= 0) dup2(load_pipe[1], STDOUT_FILENO);
      const std::string n = std::to_string(hogs), d = std::to_string(duration + 30.0);
      const std::string c = std::to_string(load_cpu);
      std::vector<const char*> child_argv = {argv[0],      "--hog-only", "true",       "--hogs", n.c_str(),
                                             "--duration", d.c_str(),    "--load-cpu", c.c_str()};
      for (const std::string& command : load_commands) {
        child_argv.push_back("--load");
        child_argv.push_back(command.c_str());
      }
      child_argv.push_back(nullptr);
      execv("/proc/self/exe", const_cast<char* const*>(child_argv.data()));
      _exit(127);
    }
    if (load_pipe[1] >= 0) close(load_pipe[1]);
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
  int load_runs = 0, load_failures = 0;
  if (hog_pid > 0) {
    kill(hog_pid, SIGTERM);
    waitpid(hog_pid, nullptr, 0);
    char counts[64] = {0};
    if (load_pipe[0] >= 0 && read(load_pipe[0], counts, sizeof(counts) - 1) > 0)
      std::sscanf(counts, "%d %d", &load_runs, &load_failures);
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
  std::string load_json = "[";
  for (size_t i = 0; i < load_commands.size(); ++i)
    load_json += (i ? ", \"" : "\"") + jsonEscape(load_commands[i]) + "\"";
  load_json += "]";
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
      "\"cpu\": %d, \"load_cpu\": %d, \"load\": %s, \"load_runs\": %d, \"load_failures\": %d, "
      "\"late_events\": %s}\n",
      robot_name.c_str(), duration, config.dt * 1e3, hogs, hogs_in_process ? "true" : "false",
      std::thread::hardware_concurrency(), u.release, rt.realtime_scheduling ? "true" : "false",
      rt.memory_locked ? "true" : "false", static_cast<unsigned long long>(s.cycles),
      static_cast<unsigned long long>(s.late_cycles), static_cast<unsigned long long>(s.overruns), s.p50_us, s.p99_us,
      s.p999_us, s.max_us, s.mean_us, s.histogram_bin_us, static_cast<unsigned long long>(st.trajectories_applied),
      static_cast<unsigned long long>(st.trajectories_refused), static_cast<unsigned long long>(rejected),
      static_cast<unsigned long long>(interface.dropped()), steal_total, reference ? "true" : "false", reference_stalls,
      static_cast<unsigned long long>(unexplained), config.cpu, load_cpu, load_json.c_str(), load_runs, load_failures,
      events.c_str());
  return s.late_cycles == 0 ? 0 : 1;
}
