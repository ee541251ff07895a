#include "replan_core/planner/phase_profile.h"

#include <time.h>

namespace replan {

namespace {
int64_t threadCpuNs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<int64_t>(t.tv_sec) * 1000000000LL + t.tv_nsec;
}
}  // namespace

const char* toString(PlannerPhase p) {
  switch (p) {
    case PlannerPhase::kOther:
      return "other";
    case PlannerPhase::kSampling:
      return "sampling";
    case PlannerPhase::kNearest:
      return "nearest";
    case PlannerPhase::kRanking:
      return "ranking";
    case PlannerPhase::kStepChecks:
      return "step_checks";
    case PlannerPhase::kCrossings:
      return "crossings";
    case PlannerPhase::kField:
      return "field";
    case PlannerPhase::kCount:
      break;
  }
  return "?";
}

void PhaseProfile::start() {
  seconds_.fill(0.0);
  current_ = PlannerPhase::kOther;
  last_ns_ = threadCpuNs();
}

PlannerPhase PhaseProfile::switchTo(PlannerPhase p) {
  const int64_t now = threadCpuNs();
  seconds_[static_cast<size_t>(current_)] += 1e-9 * static_cast<double>(now - last_ns_);
  last_ns_ = now;
  const PlannerPhase previous = current_;
  current_ = p;
  return previous;
}

}  // namespace replan
