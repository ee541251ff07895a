/// @file
/// The paper's Algorithm 1: every Δt the controller reads φ_lower(t) from its buffer, composes
/// q = [x, q_lower, q_upper] with the upper body fixed at the robot config's posture, lets the optional
/// stabilizer correct it and sends it to the robot interface.
///
/// Threads: one real-time loop thread (run by start(), or driven cycle by cycle with step() in tests), and
/// one non-real-time "command" thread (the ROS thread) that calls submit*(), requestStart/Stop() and
/// collect(). They share only atomics and the lock-free TrajectoryHandoff.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "replan_control/control_sample.h"
#include "replan_control/cycle_clock.h"
#include "replan_control/lateness_statistics.h"
#include "replan_control/robot_interface.h"
#include "replan_control/stabilizer.h"
#include "replan_control/trajectory_handoff.h"
#include "replan_core/common/logger.h"
#include "replan_core/common/parameter_table.h"
#include "replan_core/common/realtime_setup.h"
#include "replan_core/model/robot_config.h"

namespace replan {
namespace control {

/// Values match replan_msgs/ControllerState.MODE_*.
enum class ControlMode : uint8_t { kIdle = 0, kRunning = 1, kHolding = 2, kStopping = 3 };
const char* toString(ControlMode m);

/// Defaults in one place; ranges checked by validate().
struct ControlLoopConfig {
  double dt = 0.005;                  ///< s, the cycle period (φ_lower sample period)
  double late_threshold_us = 2500.0;  ///< a cycle waking later than this counts as late
  double buffer_duration = 120.0;     ///< s of samples one buffer holds (capacity = duration / dt)
  int min_lead_cycles = 2;            ///< k0 must be at least this many cycles after the current one
  int realtime_priority = 80;         ///< SCHED_FIFO priority; 0 = do not ask
  bool lock_memory = true;            ///< mlockall
  int cpu = -1;                       ///< pin the loop thread to this CPU; < 0 = not pinned
  /// rad: the controller's own continuity guard, behind the server's (its continuity_tolerance, 0.02 rad), so that
  /// a trajectory from any other publisher cannot make the legs jump
  double continuity_tolerance = 0.1;

  size_t capacity() const { return static_cast<size_t>(buffer_duration / dt + 0.5) + 1; }
  /// The ranges of parameterTable(), then late_threshold_us within one period.
  bool validate(std::string* error) const;
  /// Name, range, unit and meaning of every field: validate(), the controller node's reader, docs/PARAMETERS.md.
  static const ParameterTable<ControlLoopConfig>& parameterTable();
};

enum class SubmitStatus {
  kAccepted,
  kNotStarted,  ///< no start signal yet
  kStopped,     ///< a stop was requested; a start signal re-enables trajectories
  kTooLate,     ///< k0 not at least min_lead_cycles after the current cycle
  kPoolExhausted,
  kSpliceFailed,   ///< does not fit in the buffer, or inconsistent
  kMalformed,      ///< empty or non-finite samples
  kDiscontinuous,  ///< a leg joint jumps more than continuity_tolerance from what the buffer plays at k0
};
const char* toString(SubmitStatus s);

/// A consistent-enough view of the loop for the state topic (each field read atomically).
struct ControlLoopStatus {
  ControlMode mode = ControlMode::kIdle;
  int64_t cycle = 0;              ///< k of the last cycle run (0 before the start signal)
  int64_t cycle_deadline_ns = 0;  ///< that cycle's deadline on the loop's clock (CycleClock::nowNs()), ns
  int64_t buffer_end = 0;         ///< first cycle without a sample to play
  uint32_t active_trajectory_id = 0;
  uint64_t trajectories_applied = 0;
  uint64_t trajectories_refused = 0;  ///< handed over too late, or while stopping
  uint64_t commands_dropped = 0;      ///< filled in by the caller from the robot interface
  bool stop_requested = false;
};

class ControlLoop {
 public:
  /// `robot_interface` and `stabilizer` must outlive the loop; `stabilizer` may be nullptr (NoStabilizer).
  ControlLoop(const Robot& robot, const ControlLoopConfig& config, RobotInterface* robot_interface,
              Stabilizer* stabilizer);
  ~ControlLoop();

  const ControlLoopConfig& config() const { return config_; }
  const CommandLayout& layout() const { return layout_; }

  /// The posture held until the first trajectory (and the initial timeline). Call before start().
  void setInitialPosture(const ControlSample& hold);

  /// The loop's time base (default CLOCK_MONOTONIC); `clock` must outlive the loop. Call before start().
  void setClock(CycleClock* clock) { clock_ = clock ? clock : &monotonic_clock_; }
  const CycleClock& clock() const { return *clock_; }

  /// Starts the real-time thread: SCHED_FIFO, mlockall and CPU pinning as configured, then the cycle at
  /// absolute deadlines of the clock (clock_nanosleep, CLOCK_MONOTONIC, TIMER_ABSTIME by default). Returns what
  /// the system granted.
  RealtimeSetup start();
  /// Stops and joins the thread.
  void shutdown();
  bool running() const { return thread_.joinable(); }

  /// One cycle of Algorithm 1 (what the thread does at each deadline). Real-time safe. Public so that tests
  /// can drive the loop deterministically without the thread.
  void step();

  // ---- Command side (one non-real-time thread). ----
  /// The start signal: the clock starts at k = 0; after a stop, trajectories are accepted again.
  void requestStart() { start_requested_.store(true, std::memory_order_release); }
  /// The stop signal: finish the current step, then hold the double-support posture reached.
  void requestStop() { stop_requested_.store(true, std::memory_order_release); }
  /// Splices `samples` in from cycle k0 (the buffer before k0 is kept). Not real-time safe (copies).
  SubmitStatus submit(int64_t k0, const std::vector<ControlSample>& samples, uint32_t trajectory_id,
                      std::string* reason);
  /// An empty trajectory at k0: play up to k0, finish the step in progress there, then hold.
  SubmitStatus submitEmpty(int64_t k0, uint32_t trajectory_id, std::string* reason);
  /// Returns retired buffers to the pool; call periodically from the command thread.
  void collect();
  /// The posture the loop holds once its buffer runs out (last sample to be played), and its cycle.
  /// Command thread only.
  ControlSample heldSample(int64_t* cycle) const;

  // ---- Any thread. ----
  ControlLoopStatus status() const;
  const LatenessStatistics& statistics() const { return statistics_; }
  LatenessStatistics& statistics() { return statistics_; }
  const RealtimeSetup& realtimeSetup() const { return realtime_; }

 private:
  void threadMain();
  void compose(const ControlSample& sample, int64_t cycle);
  int64_t baseEnd() const;

  Logger log_{"replan.control"};
  ControlLoopConfig config_;
  RobotInterface* robot_;
  NoStabilizer no_stabilizer_;
  Stabilizer* stabilizer_;
  MonotonicCycleClock monotonic_clock_;
  CycleClock* clock_ = &monotonic_clock_;
  CommandLayout layout_;
  std::vector<double> posture_template_;  ///< every actuated joint; legs overwritten each cycle
  TrajectoryHandoff handoff_;
  LatenessStatistics statistics_;
  RealtimeSetup realtime_;

  // Loop-thread state (preallocated).
  JointCommandData command_;
  MeasuredStateData measured_;
  bool has_measured_ = false;
  ControlSample hold_;
  int64_t k_ = 0;
  int64_t deadline_ns_ = -1;  ///< the deadline of the cycle the thread runs; -1: step() driven by a test, now
  int64_t play_end_ = 0;
  ControlMode mode_ = ControlMode::kIdle;
  bool stopping_ = false;
  bool stopped_ = false;

  // Shared with the command side.
  std::atomic<bool> start_requested_{false};
  std::atomic<bool> stop_requested_{false};
  std::atomic<uint64_t> seq_{0};  ///< seqlock over the published_* fields below
  std::atomic<int64_t> published_cycle_{0};
  std::atomic<int64_t> published_deadline_{0};
  std::atomic<int64_t> published_play_end_{0};
  std::atomic<uint8_t> published_mode_{0};
  std::atomic<bool> published_stopped_{false};
  std::atomic<uint32_t> published_active_id_{0};
  std::atomic<uint64_t> applied_{0};
  std::atomic<uint64_t> refused_{0};
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

}  // namespace control
}  // namespace replan
