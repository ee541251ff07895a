/// @file
/// The simulation's pace: in real time, one physics step per time step of wall time; in lockstep, a stop at every
/// control boundary until the controller's command of that cycle has arrived, and at most `speed` times real time.
/// The simulation slows down rather than skips: it never passes a boundary without the command (until a timeout),
/// and when it falls behind its wall-time grid it drops the debt instead of running fast to catch up.
/// See docs/DESIGN.md "Simulation and clocks". ROS-free: the node adapts its topics to ControllerLink
/// (src/node/ros_controller_link.h).
#pragma once

#include <array>
#include <cstdint>

#include "replan_bullet_sim/pacing_clock.h"

namespace replan {
namespace sim {

/// The controller as the lockstep pacer waits on it.
class ControllerLink {
 public:
  virtual ~ControllerLink() = default;
  /// True once a controller is there: it has sent a command or publishes on the command flow.
  virtual bool connected() = 0;
  /// Commands accepted so far (0: the controller may still be starting).
  virtual uint64_t commands() = 0;
  /// True once the command of the cycle starting at simulated time `t` (s) has arrived.
  virtual bool hasCommandFor(double t) = 0;
  /// Handles the messages that arrived, waiting up to `max_wait_ns` of wall time for one.
  virtual void serve(int64_t max_wait_ns) = 0;
  /// Sends the boundary again (its measured state and /clock), so that a starting controller has a first tick.
  virtual void resendBoundary() = 0;
  /// False when the process shuts down: stop waiting.
  virtual bool ok() = 0;
};

struct PacingOptions {
  bool lockstep = false;          ///< wait for the controller's command at each control boundary
  double time_step = 0.001;       ///< s of simulated time per physics step
  double speed = 1.0;             ///< lockstep: at most this times real time; 0 = as fast as the controller answers
  double command_timeout = 1.0;   ///< wall s to wait for a cycle's command before advancing without it
  double startup_timeout = 30.0;  ///< wall s to wait for a connected controller's first command
};

/// How the wait at a control boundary ended.
enum class CommandWait {
  kNone,           ///< no wait: not in lockstep, or no controller connected
  kReceived,       ///< the cycle's command arrived
  kFirstReceived,  ///< the controller's first command arrived: lockstep from here on
  kTimedOut,       ///< no command within the timeout: the simulation advances without it
};

struct CommandWaitResult {
  CommandWait outcome = CommandWait::kNone;
  double waited_s = 0.0;   ///< wall s spent waiting
  double timeout_s = 0.0;  ///< the timeout that applied
};

/// How far the physics steps fell behind their real-time deadlines: a histogram of 0.1 ms bins up to 100 ms (the
/// last bin open-ended), preallocated. Real-time safe.
class LagStatistics {
 public:
  static constexpr int kBins = 1001;
  static constexpr int64_t kBinNs = 100000;
  void record(int64_t lag_ns);
  uint64_t count() const { return count_; }
  double maxMs() const { return 1e-6 * static_cast<double>(max_ns_); }
  /// Nearest-rank percentile (q in [0, 1]) at the bin's upper edge, ms; 0 with no sample.
  double percentileMs(double q) const;

 private:
  std::array<uint64_t, kBins> bins_{};
  uint64_t count_ = 0;
  int64_t max_ns_ = 0;
};

class StepPacer {
 public:
  static constexpr int64_t kMaxDebtNs = 50000000;  ///< behind the grid by more than this: resync, not catch up
  static constexpr int64_t kPollNs = 200000;       ///< wall ns per wait on the link
  static constexpr int64_t kResendNs = 100000000;  ///< wall ns between clock resends while the controller starts

  /// `clock` outlives the pacer. `options` are valid (the node's parameter reader checks their ranges).
  StepPacer(const PacingOptions& options, PacingClock* clock);

  /// Starts the wall-time grid now. Before the first step.
  void start();
  /// At a control boundary (simulated time `t`, s): in lockstep with a connected controller, serves the link until
  /// the command of the cycle starting at `t` has arrived, for up to the command timeout (the startup timeout
  /// before its first command, re-sending the clock every 0.1 s meanwhile). Blocks; as real-time safe as the link.
  CommandWaitResult awaitCommand(double t, ControllerLink* link);
  /// After each physics step: sleeps until the step's wall deadline on the grid (a time step in real time, a time
  /// step / speed in lockstep, none when unpaced). Returns true when it was more than 50 ms behind and restarted the
  /// grid from now. Real-time safe with MonotonicPacingClock.
  bool paceStep();

  /// Boundaries passed without the command.
  uint64_t timeouts() const { return timeouts_; }
  /// Restarts of the grid (falling behind by more than 50 ms).
  uint64_t resyncs() const { return resyncs_; }
  /// Simulated time from which boundaries waited for the controller; -1 while none did.
  double lockstepFrom() const { return lockstep_from_; }
  /// Wall ns per physics step (0 = unpaced).
  int64_t periodNs() const { return period_ns_; }
  /// Per paced step: how late it came to its wall deadline (0 when early), the debt a resync dropped included.
  const LagStatistics& lag() const { return lag_; }
  /// Wall time since start() minus the simulated time paced since, s (> 0: behind real time for good, which only
  /// resyncs leave; 0 when unpaced).
  double behindRealTime() const { return 1e-9 * static_cast<double>(dropped_ns_); }

 private:
  PacingOptions options_;
  PacingClock* clock_;
  int64_t period_ns_ = 0;
  int64_t next_ns_ = 0;
  uint64_t timeouts_ = 0;
  uint64_t resyncs_ = 0;
  double lockstep_from_ = -1.0;
  LagStatistics lag_;
  int64_t dropped_ns_ = 0;
};

}  // namespace sim
}  // namespace replan
