#include "replan_core/gait/zmp_reference.h"

#include "replan_core/gait/interpolation.h"

namespace replan {
namespace {

Eigen::Vector2d evaluate(const ZmpSegment& s, int64_t k) {
  if (s.end <= s.begin) return s.to;
  const double tau = static_cast<double>(k - s.begin) / static_cast<double>(s.end - s.begin);
  return s.from + quinticStep(tau) * (s.to - s.from);
}

}  // namespace

void ZmpReference::add(int64_t begin, int64_t end, const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  segments_.push_back({begin, end, from, to});
}

Eigen::Vector2d ZmpReference::at(int64_t k) const {
  if (segments_.empty()) return Eigen::Vector2d::Zero();
  if (k < segments_.front().begin) return segments_.front().from;
  // Few segments per trajectory (two per step): a backward scan from the end finds the one in force.
  for (size_t i = segments_.size(); i-- > 0;) {
    const ZmpSegment& s = segments_[i];
    if (k >= s.begin) return k < s.end ? evaluate(s, k) : s.to;
  }
  return segments_.front().from;
}

void ZmpReference::fill(int64_t k_begin, int64_t count, double* x, double* y) const {
  size_t seg = 0;
  for (int64_t i = 0; i < count; ++i) {
    const int64_t k = k_begin + i;
    Eigen::Vector2d p;
    if (segments_.empty()) {
      p.setZero();
    } else if (k < segments_.front().begin) {
      p = segments_.front().from;
    } else {
      while (seg + 1 < segments_.size() && k >= segments_[seg + 1].begin) ++seg;
      const ZmpSegment& s = segments_[seg];
      p = k < s.end ? evaluate(s, k) : s.to;
    }
    x[i] = p.x();
    y[i] = p.y();
  }
}

}  // namespace replan
