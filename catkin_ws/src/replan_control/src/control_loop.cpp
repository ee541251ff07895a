#include "replan_control/control_loop.h"

#include <cmath>
#include <future>
#include <stdexcept>

namespace replan {
namespace control {
namespace {

bool finite(const ControlSample& s) {
  for (double q : s.q)
    if (!std::isfinite(q)) return false;
  return s.base_position.allFinite() && s.base_orientation.coeffs().allFinite() && s.com.allFinite() &&
         s.zmp.allFinite();
}

}  // namespace

const char* toString(ControlMode m) {
  switch (m) {
    case ControlMode::kIdle:
      return "idle";
    case ControlMode::kRunning:
      return "running";
    case ControlMode::kHolding:
      return "holding";
    case ControlMode::kStopping:
      return "stopping";
  }
  return "?";
}

const char* toString(SubmitStatus s) {
  switch (s) {
    case SubmitStatus::kAccepted:
      return "accepted";
    case SubmitStatus::kNotStarted:
      return "not started";
    case SubmitStatus::kStopped:
      return "stopped";
    case SubmitStatus::kTooLate:
      return "too late";
    case SubmitStatus::kPoolExhausted:
      return "no free buffer";
    case SubmitStatus::kSpliceFailed:
      return "splice failed";
    case SubmitStatus::kMalformed:
      return "malformed";
    case SubmitStatus::kDiscontinuous:
      return "discontinuous";
  }
  return "?";
}

const ParameterTable<ControlLoopConfig>& ControlLoopConfig::parameterTable() {
  using P = ControlLoopConfig;
  using R = ParameterRange;
  static const ParameterTable<P> table = {
      {"dt", &P::dt, R::closed(0.001, 0.05), "s", "the cycle period (the trajectory's sample period)"},
      {"late_threshold_us", &P::late_threshold_us, R::closed(1.0, 50000.0), "us",
       "a cycle waking later than this counts as late (at most dt)"},
      {"buffer_duration", &P::buffer_duration, R::closed(1.0, 600.0), "s", "of samples one buffer holds"},
      {"min_lead_cycles", &P::min_lead_cycles, R::closed(1, 1000), "",
       "k0 must be at least this many cycles after the current one"},
      {"realtime_priority", &P::realtime_priority, R::closed(0, 99), "", "SCHED_FIFO priority (0: do not ask)"},
      {"lock_memory", &P::lock_memory, R(), "", "mlockall"},
      {"cpu", &P::cpu, R::closed(-1, 1023), "", "pin the loop thread to this CPU (-1: not pinned)"},
      {"continuity_tolerance", &P::continuity_tolerance, R::closed(1e-3, 3.2), "rad",
       "refuse a trajectory whose first sample moves a leg joint further than this from what the buffer plays at k0 "
       "(a guard behind the server's check)"},
  };
  return table;
}

bool ControlLoopConfig::validate(std::string* error) const {
  if (!validateTable(parameterTable(), *this, "controller", error)) return false;
  if (late_threshold_us > dt * 1e6) {
    *error = "controller parameter 'late_threshold_us' = " + std::to_string(late_threshold_us) + " above dt";
    return false;
  }
  return true;
}

ControlLoop::ControlLoop(const Robot& robot, const ControlLoopConfig& config, RobotInterface* robot_interface,
                         Stabilizer* stabilizer)
    : config_(config),
      robot_(robot_interface),
      stabilizer_(stabilizer ? stabilizer : &no_stabilizer_),
      handoff_(config.capacity()),
      statistics_(config.late_threshold_us) {
  const RobotModel& model = robot.model;
  if (model.numActuated() > kMaxJoints)
    throw std::invalid_argument("robot has more actuated joints than the command holds");
  layout_.dt = config_.dt;
  for (int j : model.actuatedJoints()) layout_.joint_names.push_back(model.joints()[static_cast<size_t>(j)].name);
  for (int s = 0; s < 2; ++s)
    for (int i = 0; i < 6; ++i) layout_.leg_index[static_cast<size_t>(6 * s + i)] = robot.legs[s].qIndices()[i];
  const Eigen::VectorXd posture = robot.composeConfiguration(Vector6d::Zero(), Vector6d::Zero());
  posture_template_.assign(posture.data(), posture.data() + posture.size());
  command_.num_joints = model.numActuated();
  std::string error;
  if (!stabilizer_->configure(layout_, &error))
    throw std::invalid_argument(std::string("stabilizer ") + stabilizer_->name() + " refused the layout: " + error);
}

ControlLoop::~ControlLoop() { shutdown(); }

void ControlLoop::setInitialPosture(const ControlSample& hold) {
  hold_ = hold;
  hold_.v.fill(0.0);
  handoff_.initialize(0, hold_);
  play_end_ = 1;
  published_play_end_.store(play_end_);
}

RealtimeSetup ControlLoop::start() {
  if (thread_.joinable()) return realtime_;
  quit_.store(false);
  std::promise<RealtimeSetup> ready;
  std::future<RealtimeSetup> granted = ready.get_future();
  thread_ = std::thread([this, &ready] {
    RealtimeSetup setup;
    pinToCpu(config_.cpu, &setup);
    setRealtimePriority(config_.realtime_priority, &setup);
    lockMemory(config_.lock_memory, 256 * 1024, &setup);
    realtime_ = setup;
    ready.set_value(setup);
    threadMain();
  });
  realtime_ = granted.get();
  (realtime_.memory_locked ? log_.info("%s", realtime_.memory_message.c_str())
                           : log_.warn("%s", realtime_.memory_message.c_str()));
  (realtime_.realtime_scheduling ? log_.info("%s", realtime_.scheduling_message.c_str())
                                 : log_.warn("%s", realtime_.scheduling_message.c_str()));
  log_.info("%s; loop at %.1f Hz", realtime_.cpu_message.c_str(), 1.0 / config_.dt);
  return realtime_;
}

void ControlLoop::shutdown() {
  quit_.store(true);
  if (thread_.joinable()) thread_.join();
}

void ControlLoop::threadMain() {
  const int64_t period = static_cast<int64_t>(std::llround(config_.dt * 1e9));
  int64_t deadline = clock_->firstDeadline(period);
  while (!quit_.load(std::memory_order_relaxed)) {
    int64_t woke = clock_->nowNs();
    while (woke < deadline && !quit_.load(std::memory_order_relaxed)) {
      clock_->sleepUntil(deadline);
      woke = clock_->nowNs();
    }
    if (quit_.load(std::memory_order_relaxed)) break;
    deadline_ns_ = deadline;
    step();
    const int64_t done = clock_->nowNs();
    // A late cycle is never skipped: the next deadlines stay on the grid and the loop catches up.
    statistics_.recordCycle(woke - deadline, done > deadline + period, deadline);
    deadline += period;
  }
}

void ControlLoop::compose(const ControlSample& sample, int64_t cycle) {
  command_.cycle = cycle;
  command_.deadline_ns = deadline_ns_ >= 0 ? deadline_ns_ : clock_->nowNs();
  const int n = command_.num_joints;
  for (int i = 0; i < n; ++i) {
    command_.position[static_cast<size_t>(i)] = posture_template_[static_cast<size_t>(i)];
    command_.velocity[static_cast<size_t>(i)] = 0.0;
  }
  for (int j = 0; j < kLegJoints; ++j) {
    const size_t i = static_cast<size_t>(layout_.leg_index[static_cast<size_t>(j)]);
    command_.position[i] = sample.q[static_cast<size_t>(j)];
    command_.velocity[i] = sample.v[static_cast<size_t>(j)];
  }
  command_.base_position = sample.base_position;
  command_.base_orientation = sample.base_orientation;
  command_.com = sample.com;
  command_.zmp = sample.zmp;
  command_.support = sample.support;
  command_.step_index = sample.step_index;
}

void ControlLoop::step() {
  // Signals.
  if (start_requested_.exchange(false, std::memory_order_acq_rel)) {
    if (mode_ == ControlMode::kIdle) {
      k_ = 0;
      mode_ = ControlMode::kRunning;
    }
    stopping_ = false;
    stopped_ = false;
  }
  if (stop_requested_.exchange(false, std::memory_order_acq_rel) && mode_ != ControlMode::kIdle && !stopped_)
    stopping_ = true;

  // Hand-over: adopt a new timeline only if it still starts in the future and continues what is played.
  if (const TrajectoryBuffer* pending = handoff_.takePending()) {
    const bool accept = mode_ != ControlMode::kIdle && !stopping_ && !stopped_ && handoff_.continuesActive(pending) &&
                        pending->beginIndex() <= k_ && k_ <= pending->spliceIndex();
    if (accept) {
      handoff_.adopt(pending);
      play_end_ = pending->endIndex();
      applied_.fetch_add(1, std::memory_order_relaxed);
    } else {
      handoff_.refuse(pending);
      refused_.fetch_add(1, std::memory_order_relaxed);
    }
  }

  // Read φ_lower(t); hold the last posture when there is none.
  const TrajectoryBuffer& buffer = handoff_.active();
  const ControlSample* sample = &hold_;
  if (mode_ != ControlMode::kIdle) {
    if (k_ < play_end_ && buffer.contains(k_)) {
      sample = &buffer.at(k_);
      hold_ = *sample;
      hold_.v.fill(0.0);
      mode_ = stopping_ ? ControlMode::kStopping : ControlMode::kRunning;
      if (stopping_ && sample->support == 0) {
        // The step in progress has touched down (or none was in progress): stay in this double support.
        play_end_ = k_ + 1;
        stopping_ = false;
        stopped_ = true;
        mode_ = ControlMode::kHolding;
      }
    } else {
      statistics_.recordUnderrun();
      stopping_ = false;
      mode_ = ControlMode::kHolding;
    }
  }

  // q = [x, q_lower, q_upper], stabilized, to the robot.
  compose(*sample, mode_ == ControlMode::kIdle ? -1 : k_);
  if (robot_->readMeasured(&measured_)) has_measured_ = true;
  stabilizer_->correct(*sample, has_measured_ ? &measured_ : nullptr, &command_);
  robot_->write(command_);

  // Publish the timeline (seqlock: the reader retries while a write is in progress).
  seq_.fetch_add(1, std::memory_order_acq_rel);
  published_cycle_.store(mode_ == ControlMode::kIdle ? 0 : k_, std::memory_order_relaxed);
  published_deadline_.store(command_.deadline_ns, std::memory_order_relaxed);
  published_play_end_.store(play_end_, std::memory_order_relaxed);
  published_mode_.store(static_cast<uint8_t>(mode_), std::memory_order_relaxed);
  published_stopped_.store(stopped_ || stopping_, std::memory_order_relaxed);
  published_active_id_.store(buffer.trajectoryId(), std::memory_order_relaxed);
  seq_.fetch_add(1, std::memory_order_release);
  if (mode_ != ControlMode::kIdle) ++k_;
}

int64_t ControlLoop::baseEnd() const {
  return handoff_.latestIsActive() ? published_play_end_.load(std::memory_order_acquire) : INT64_MAX;
}

SubmitStatus ControlLoop::submit(int64_t k0, const std::vector<ControlSample>& samples, uint32_t trajectory_id,
                                 std::string* reason) {
  const ControlLoopStatus now = status();
  if (now.mode == ControlMode::kIdle) {
    *reason = "no start signal yet";
    return SubmitStatus::kNotStarted;
  }
  if (now.stop_requested || stop_requested_.load()) {
    *reason = "stop requested: waiting for a start signal";
    return SubmitStatus::kStopped;
  }
  if (k0 - now.cycle < config_.min_lead_cycles) {
    *reason = "start index " + std::to_string(k0) + " is less than " + std::to_string(config_.min_lead_cycles) +
              " cycles after the current cycle " + std::to_string(now.cycle);
    return SubmitStatus::kTooLate;
  }
  if (samples.empty()) {
    *reason = "no sample";
    return SubmitStatus::kMalformed;
  }
  for (size_t i = 0; i < samples.size(); ++i) {
    if (!finite(samples[i])) {
      *reason = "sample " + std::to_string(i) + " is not finite";
      return SubmitStatus::kMalformed;
    }
  }
  const TrajectoryBuffer& base = handoff_.latest();
  if (!base.empty() && k0 >= base.beginIndex()) {
    double gap = 0.0;
    const int j = largestJointGap(base.playedAt(k0, baseEnd()), samples.front(), &gap);
    if (gap > config_.continuity_tolerance) {
      *reason = "at k0 = " + std::to_string(k0) + " " +
                layout_.joint_names[static_cast<size_t>(layout_.leg_index[static_cast<size_t>(j)])] + " jumps " +
                std::to_string(gap) + " rad from the buffer (tolerance " +
                std::to_string(config_.continuity_tolerance) + ")";
      return SubmitStatus::kDiscontinuous;
    }
  }
  TrajectoryBuffer* spare = handoff_.acquireSpare();
  if (!spare) {
    *reason = "every trajectory buffer is in use";
    return SubmitStatus::kPoolExhausted;
  }
  const SpliceStatus s = spare->splice(handoff_.latest(), now.cycle, k0, samples.data(), samples.size(), trajectory_id,
                                       config_.dt, baseEnd());
  if (s != SpliceStatus::kOk) {
    handoff_.release(spare);
    *reason = toString(s);
    return SubmitStatus::kSpliceFailed;
  }
  handoff_.submit(spare);
  return SubmitStatus::kAccepted;
}

SubmitStatus ControlLoop::submitEmpty(int64_t k0, uint32_t trajectory_id, std::string* reason) {
  const ControlLoopStatus now = status();
  if (now.mode == ControlMode::kIdle) {
    *reason = "no start signal yet";
    return SubmitStatus::kNotStarted;
  }
  // An empty trajectory may arrive late: the stop then acts from the next cycle that can still change.
  const int64_t from = std::max(k0, now.cycle + config_.min_lead_cycles);
  TrajectoryBuffer* spare = handoff_.acquireSpare();
  if (!spare) {
    *reason = "every trajectory buffer is in use";
    return SubmitStatus::kPoolExhausted;
  }
  const SpliceStatus s = spare->truncateAtTouchDown(handoff_.latest(), now.cycle, from, trajectory_id, baseEnd());
  if (s != SpliceStatus::kOk) {
    handoff_.release(spare);
    *reason = toString(s);
    return SubmitStatus::kSpliceFailed;
  }
  handoff_.submit(spare);
  return SubmitStatus::kAccepted;
}

void ControlLoop::collect() { handoff_.collect(); }

ControlSample ControlLoop::heldSample(int64_t* cycle) const {
  const ControlLoopStatus s = status();
  const TrajectoryBuffer& active = handoff_.publishedActive();
  const int64_t end = std::max(std::min(s.buffer_end, active.endIndex()), active.beginIndex() + 1);
  ControlSample held = active.at(end - 1);
  held.v.fill(0.0);
  if (cycle) *cycle = end - 1;
  return held;
}

ControlLoopStatus ControlLoop::status() const {
  ControlLoopStatus s;
  for (;;) {
    const uint64_t before = seq_.load(std::memory_order_acquire);
    if (before & 1u) continue;
    s.cycle = published_cycle_.load(std::memory_order_relaxed);
    s.cycle_deadline_ns = published_deadline_.load(std::memory_order_relaxed);
    s.buffer_end = published_play_end_.load(std::memory_order_relaxed);
    s.mode = static_cast<ControlMode>(published_mode_.load(std::memory_order_relaxed));
    s.stop_requested = published_stopped_.load(std::memory_order_relaxed);
    s.active_trajectory_id = published_active_id_.load(std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_acquire);
    if (seq_.load(std::memory_order_relaxed) == before) break;
  }
  s.trajectories_applied = applied_.load(std::memory_order_relaxed);
  s.trajectories_refused = refused_.load(std::memory_order_relaxed);
  return s;
}

}  // namespace control
}  // namespace replan
