#include "replan_core/swept_volume/volume_contexts.h"

#include <Eigen/Core>
#include <algorithm>

namespace replan {

Pose2D standingStance(const MotionSource& motion) {
  const WalkState rest = motion.standing(Pose2D());
  return rest.feet[static_cast<int>(Side::kRight)].relative(rest.feet[static_cast<int>(Side::kLeft)]);
}

std::vector<std::vector<int>> octantOrder(const std::vector<Pose2D>& poses) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = -lo;
  for (const auto& p : poses) {
    lo = lo.cwiseMin(Eigen::Vector3d(p.x, p.y, p.yaw));
    hi = hi.cwiseMax(Eigen::Vector3d(p.x, p.y, p.yaw));
  }
  const Eigen::Vector3d mid = 0.5 * (lo + hi), range = (hi - lo).cwiseMax(1e-9);
  std::vector<std::vector<int>> out(8);
  for (int o = 0; o < 8; ++o) {
    const Eigen::Vector3d d(o & 1 ? 1 : -1, o & 2 ? 1 : -1, o & 4 ? 1 : -1);
    std::vector<std::pair<double, int>> order;
    for (size_t i = 0; i < poses.size(); ++i) {
      const Eigen::Vector3d u = (Eigen::Vector3d(poses[i].x, poses[i].y, poses[i].yaw) - mid).cwiseQuotient(range);
      order.emplace_back(-d.dot(u), static_cast<int>(i));
    }
    std::sort(order.begin(), order.end());
    for (const auto& e : order) out[static_cast<size_t>(o)].push_back(e.second);
  }
  return out;
}

/// Where x's motion switches along the segment from the stance to each of `corners` as previous step: bisection to
/// 1e-4 of the segment, both sides kept; per apex level.
std::vector<std::vector<Pose2D>> switchPoses(const ActionSet& cand, const MotionSource& motion, const Pose2D& stance,
                                             const std::vector<Pose2D>& corners) {
  auto variantAfter = [&](const Pose2D& p, double h) {
    // x (a left swing) starts at the left sole; its stance is the right sole that p placed.
    return motion.lowers_waist && motion.lowers_waist(Pose2D().compose(mirrorPose(p)), Pose2D(), h);
  };
  std::vector<std::vector<Pose2D>> extra(cand.apexLevels().size());
  for (size_t l = 0; l < cand.apexLevels().size(); ++l) {
    const double h = cand.apexLevels()[l];
    for (const Pose2D& c : corners) {
      const bool at_stance = variantAfter(stance, h);
      if (variantAfter(c, h) == at_stance) continue;
      double f_same = 0.0, f_other = 1.0;
      while (f_other - f_same > 1e-4) {
        const double f = 0.5 * (f_same + f_other);
        (variantAfter(lerpPose(stance, c, f), h) == at_stance ? f_same : f_other) = f;
      }
      extra[l].push_back(lerpPose(stance, c, f_same));
      extra[l].push_back(lerpPose(stance, c, f_other));
    }
  }
  return extra;
}

}  // namespace replan
