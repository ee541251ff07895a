#include "replan_bullet_sim/step_pacer.h"

#include <algorithm>
#include <cmath>

namespace replan {
namespace sim {

StepPacer::StepPacer(const PacingOptions& options, PacingClock* clock) : options_(options), clock_(clock) {
  const double period =
      options_.lockstep ? (options_.speed > 0.0 ? options_.time_step / options_.speed : 0.0) : options_.time_step;
  period_ns_ = static_cast<int64_t>(period * 1e9);
}

void StepPacer::start() { next_ns_ = clock_->nowNs(); }

CommandWaitResult StepPacer::awaitCommand(double t, ControllerLink* link) {
  CommandWaitResult result;
  // Waiting from the connection on, not from the first command received: a clock running free until the first
  // command arrived made a controller that missed a tick in that window count late cycles (12 in one CI run).
  if (!options_.lockstep || !link->connected()) return result;
  if (lockstep_from_ < 0.0) lockstep_from_ = t;
  const int64_t waiting_since = clock_->nowNs();
  // Until the first command the controller may still be starting: wait for it (the boundary re-sent every 0.1 s, so
  // that it has a first reading) for up to the startup timeout, never advancing meanwhile: an advance that raced the
  // controller's first wake-up counted that cycle one period late.
  const bool starting = link->commands() == 0;
  result.timeout_s = starting ? options_.startup_timeout : options_.command_timeout;
  const int64_t give_up = waiting_since + static_cast<int64_t>(result.timeout_s * 1e9);
  int64_t resend = waiting_since + kResendNs;
  while (link->ok() && !link->hasCommandFor(t) && clock_->nowNs() < give_up) {
    link->serve(kPollNs);
    if (starting && clock_->nowNs() > resend) {
      link->resendBoundary();
      resend += kResendNs;
    }
  }
  result.waited_s = 1e-9 * static_cast<double>(clock_->nowNs() - waiting_since);
  if (!link->hasCommandFor(t)) {
    ++timeouts_;
    result.outcome = CommandWait::kTimedOut;
  } else {
    result.outcome = starting ? CommandWait::kFirstReceived : CommandWait::kReceived;
  }
  return result;
}

void LagStatistics::record(int64_t lag_ns) {
  if (lag_ns < 0) lag_ns = 0;
  ++bins_[static_cast<size_t>(std::min<int64_t>(lag_ns / kBinNs, kBins - 1))];
  ++count_;
  max_ns_ = std::max(max_ns_, lag_ns);
}

double LagStatistics::percentileMs(double q) const {
  if (count_ == 0) return 0.0;
  const uint64_t rank = std::min<uint64_t>(count_, static_cast<uint64_t>(std::ceil(q * static_cast<double>(count_))));
  uint64_t seen = 0;
  for (int i = 0; i < kBins; ++i) {
    seen += bins_[static_cast<size_t>(i)];
    if (seen >= std::max<uint64_t>(rank, 1)) return i == kBins - 1 ? maxMs() : 1e-6 * kBinNs * (i + 1);
  }
  return maxMs();
}

bool StepPacer::paceStep() {
  if (period_ns_ <= 0) return false;
  next_ns_ += period_ns_;
  const int64_t now = clock_->nowNs();
  lag_.record(now - next_ns_);
  if (now - next_ns_ > kMaxDebtNs) {  // drop the debt instead of running fast to catch up
    dropped_ns_ += now - next_ns_;
    next_ns_ = now;
    ++resyncs_;
    return true;
  }
  clock_->sleepUntil(next_ns_);
  return false;
}

}  // namespace sim
}  // namespace replan
