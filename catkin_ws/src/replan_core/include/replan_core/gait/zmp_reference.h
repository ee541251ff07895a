/// @file
/// The ZMP reference: a chain of segments on the cycle timeline. A segment holds the ZMP still (from == to,
/// single support on the sole centre) or moves it with a quintic profile, zero velocity at both ends, from one
/// support to the next across a double support.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace replan {

struct ZmpSegment {
  int64_t begin = 0;  ///< first cycle
  int64_t end = 0;    ///< one past the last cycle
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  Eigen::Vector2d to = Eigen::Vector2d::Zero();
};

class ZmpReference {
 public:
  void clear() { segments_.clear(); }
  /// Appends a segment; segments must be added in time order and must not overlap.
  void add(int64_t begin, int64_t end, const Eigen::Vector2d& from, const Eigen::Vector2d& to);
  const std::vector<ZmpSegment>& segments() const { return segments_; }
  bool empty() const { return segments_.empty(); }

  /// The reference at cycle k; before the first segment it is the first `from`, after the last the last `to`,
  /// and in a gap between segments the previous `to`.
  Eigen::Vector2d at(int64_t k) const;
  /// Writes the reference for cycles [k_begin, k_begin + count) into x[] and y[]. Linear in count.
  void fill(int64_t k_begin, int64_t count, double* x, double* y) const;

 private:
  std::vector<ZmpSegment> segments_;
};

}  // namespace replan
