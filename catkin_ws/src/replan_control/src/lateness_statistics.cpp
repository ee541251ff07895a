#include "replan_control/lateness_statistics.h"

#include <algorithm>
#include <cmath>

namespace replan {
namespace control {

double LatenessSnapshot::quantile(double q) const {
  if (cycles == 0 || histogram.empty()) return 0.0;
  const uint64_t rank = static_cast<uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(cycles)));
  uint64_t cumulative = 0;
  for (size_t i = 0; i < histogram.size(); ++i) {
    cumulative += histogram[i];
    if (cumulative >= std::max<uint64_t>(rank, 1)) {
      if (i + 1 == histogram.size()) return max_us;
      return std::min(max_us, histogram_bin_us * static_cast<double>(i + 1));
    }
  }
  return max_us;
}

void LatenessStatistics::recordCycle(int64_t lateness_ns, bool overrun, int64_t deadline_ns) {
  const int64_t ns = std::max<int64_t>(lateness_ns, 0);
  cycles_.fetch_add(1, std::memory_order_relaxed);
  if (static_cast<double>(ns) > late_threshold_us_ * 1e3) {
    const uint64_t index = late_.fetch_add(1, std::memory_order_relaxed);
    if (index < static_cast<uint64_t>(kLateEvents)) {
      late_deadline_ns_[index].store(deadline_ns, std::memory_order_relaxed);
      late_ns_[index].store(ns, std::memory_order_relaxed);
    }
  }
  if (overrun) overruns_.fetch_add(1, std::memory_order_relaxed);
  sum_ns_.fetch_add(static_cast<uint64_t>(ns), std::memory_order_relaxed);
  int64_t max = max_ns_.load(std::memory_order_relaxed);
  while (ns > max && !max_ns_.compare_exchange_weak(max, ns, std::memory_order_relaxed)) {
  }
  const int64_t bin = std::min<int64_t>(ns / static_cast<int64_t>(kBinUs * 1e3), kBins);
  histogram_[static_cast<size_t>(bin)].fetch_add(1, std::memory_order_relaxed);
}

void LatenessStatistics::reset() {
  cycles_ = 0;
  late_ = 0;
  underruns_ = 0;
  overruns_ = 0;
  max_ns_ = 0;
  sum_ns_ = 0;
  for (auto& h : histogram_) h = 0;
  for (auto& e : late_deadline_ns_) e = 0;
  for (auto& e : late_ns_) e = 0;
}

LatenessSnapshot LatenessStatistics::snapshot() const {
  LatenessSnapshot s;
  s.late_threshold_us = late_threshold_us_;
  s.histogram_bin_us = kBinUs;
  s.histogram.resize(histogram_.size());
  uint64_t counted = 0;
  for (size_t i = 0; i < histogram_.size(); ++i) {
    s.histogram[i] = histogram_[i].load(std::memory_order_relaxed);
    counted += s.histogram[i];
  }
  // Quantiles over the histogram's own total, so a cycle recorded between two loads cannot skew them.
  s.cycles = counted;
  s.late_cycles = late_.load(std::memory_order_relaxed);
  s.underruns = underruns_.load(std::memory_order_relaxed);
  s.overruns = overruns_.load(std::memory_order_relaxed);
  s.max_us = static_cast<double>(max_ns_.load(std::memory_order_relaxed)) * 1e-3;
  s.mean_us = counted ? static_cast<double>(sum_ns_.load(std::memory_order_relaxed)) * 1e-3 / counted : 0.0;
  const uint64_t events = std::min<uint64_t>(s.late_cycles, kLateEvents);
  for (uint64_t i = 0; i < events; ++i)
    s.late_events.emplace_back(late_deadline_ns_[i].load(std::memory_order_relaxed),
                               late_ns_[i].load(std::memory_order_relaxed));
  s.p50_us = s.quantile(0.5);
  s.p99_us = s.quantile(0.99);
  s.p999_us = s.quantile(0.999);
  return s;
}

}  // namespace control
}  // namespace replan
