/// @file
/// Timing statistics of the 200 Hz loop, kept with atomics so that the loop records without locks and any
/// thread reads a consistent-enough snapshot (each counter is exact; counters are read one after another).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <utility>
#include <vector>

namespace replan {
namespace control {

struct LatenessSnapshot {
  uint64_t cycles = 0;
  uint64_t late_cycles = 0;  ///< lateness above late_threshold_us
  uint64_t underruns = 0;
  uint64_t overruns = 0;  ///< cycles whose work ended after the next deadline
  double late_threshold_us = 0.0;
  double histogram_bin_us = 0.0;
  std::vector<uint64_t> histogram;                   ///< last bin open-ended
  double p50_us = 0.0, p99_us = 0.0, p999_us = 0.0;  ///< upper edge of the bin holding the quantile
  double max_us = 0.0;                               ///< exact
  double mean_us = 0.0;
  /// The first late cycles: CLOCK_MONOTONIC deadline (ns) and lateness (ns), to correlate with the system.
  std::vector<std::pair<int64_t, int64_t>> late_events;

  /// Upper edge of the histogram bin holding quantile q in [0, 1]; max_us for the open-ended bin.
  double quantile(double q) const;
};

class LatenessStatistics {
 public:
  static constexpr int kBins = 1000;  ///< 5 µs bins up to 5 ms, then one open-ended bin
  static constexpr double kBinUs = 5.0;

  explicit LatenessStatistics(double late_threshold_us = 2500.0) : late_threshold_us_(late_threshold_us) {}

  /// Enough to attribute every late cycle of a long run: one 100 ms host stall alone makes 20 of them.
  static constexpr int kLateEvents = 1024;

  /// One cycle woke `lateness_ns` after its CLOCK_MONOTONIC `deadline_ns`. Real-time safe (lock-free atomics).
  void recordCycle(int64_t lateness_ns, bool overrun, int64_t deadline_ns = 0);
  /// One cycle had no sample to play. Real-time safe.
  void recordUnderrun() { underruns_.fetch_add(1, std::memory_order_relaxed); }
  /// Clears every counter. Call while no cycle is recorded (not real-time safe against concurrent records).
  void reset();

  double lateThresholdUs() const { return late_threshold_us_; }
  uint64_t cycles() const { return cycles_.load(std::memory_order_relaxed); }
  uint64_t lateCycles() const { return late_.load(std::memory_order_relaxed); }
  uint64_t underruns() const { return underruns_.load(std::memory_order_relaxed); }
  /// Not real-time safe (allocates the histogram copy).
  LatenessSnapshot snapshot() const;

 private:
  double late_threshold_us_;
  std::atomic<uint64_t> cycles_{0};
  std::atomic<uint64_t> late_{0};
  std::atomic<uint64_t> underruns_{0};
  std::atomic<uint64_t> overruns_{0};
  std::atomic<int64_t> max_ns_{0};
  std::atomic<uint64_t> sum_ns_{0};
  std::array<std::atomic<uint64_t>, kBins + 1> histogram_{};
  std::array<std::atomic<int64_t>, kLateEvents> late_deadline_ns_{};
  std::array<std::atomic<int64_t>, kLateEvents> late_ns_{};
};

}  // namespace control
}  // namespace replan
