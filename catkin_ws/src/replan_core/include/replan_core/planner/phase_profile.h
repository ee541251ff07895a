/// @file
/// Where a planning query's thread CPU time goes: exclusive time per phase (sampling, nearest neighbour, action
/// ranking, step checks, crossings, the cost-to-go field), read from CLOCK_THREAD_CPUTIME_ID at each phase change.
#pragma once

#include <array>
#include <cstdint>

namespace replan {

enum class PlannerPhase { kOther, kSampling, kNearest, kRanking, kStepChecks, kCrossings, kField, kCount };
const char* toString(PlannerPhase p);
constexpr int kPlannerPhaseCount = static_cast<int>(PlannerPhase::kCount);

/// Thread CPU seconds by phase, exclusive: a nested phase's time is not counted in the one around it.
using PhaseSeconds = std::array<double, kPlannerPhaseCount>;

class PhaseProfile {
 public:
  /// Starts attributing to PlannerPhase::kOther.
  void start();
  /// Attributes the time since the last change to the current phase, then makes `p` current; returns the old one.
  PlannerPhase switchTo(PlannerPhase p);
  /// The totals so far (the current phase up to the last change).
  const PhaseSeconds& seconds() const { return seconds_; }

  /// Makes `p` current for the scope's life (no-op on a null profile).
  class Scope {
   public:
    Scope(PhaseProfile* profile, PlannerPhase p) : profile_(profile) {
      if (profile_) previous_ = profile_->switchTo(p);
    }
    ~Scope() {
      if (profile_) profile_->switchTo(previous_);
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    PhaseProfile* profile_;
    PlannerPhase previous_ = PlannerPhase::kOther;
  };

 private:
  PhaseSeconds seconds_{};
  PlannerPhase current_ = PlannerPhase::kOther;
  int64_t last_ns_ = 0;
};

}  // namespace replan
