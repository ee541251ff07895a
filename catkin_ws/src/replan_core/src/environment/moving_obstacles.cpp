#include "replan_core/environment/moving_obstacles.h"

#include <algorithm>
#include <cmath>

namespace replan {

bool boxesOverlap(const Eigen::Isometry3d& a, const Eigen::Vector3d& ha, const Eigen::Isometry3d& b,
                  const Eigen::Vector3d& hb) {
  // Gottschalk's 15 axes, in a's frame; the epsilon keeps parallel edges from hiding an overlap.
  constexpr double kEps = 1e-9;
  const Eigen::Matrix3d r = a.linear().transpose() * b.linear();
  const Eigen::Matrix3d abs_r = r.cwiseAbs().array() + kEps;
  const Eigen::Vector3d t = a.linear().transpose() * (b.translation() - a.translation());
  for (int i = 0; i < 3; ++i)
    if (std::abs(t[i]) > ha[i] + abs_r.row(i).dot(hb)) return false;
  for (int j = 0; j < 3; ++j)
    if (std::abs(t.dot(r.col(j))) > ha.dot(abs_r.col(j)) + hb[j]) return false;
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = ha[i1] * abs_r(i2, j) + ha[i2] * abs_r(i1, j);
      const double rb = hb[j1] * abs_r(i, j2) + hb[j2] * abs_r(i, j1);
      if (std::abs(t[i2] * r(i1, j) - t[i1] * r(i2, j)) > ra + rb) return false;
    }
  }
  return true;
}

void MovingObstacles::sweptBox(const MovingObstacle& o, double t_begin, double t_end, Eigen::Isometry3d* pose,
                               Eigen::Vector3d* half) const {
  const ObstacleMotion& m = o.motion;
  const double a = std::max(0.0, t_begin - m.stamp), b = std::max(a, t_end - m.stamp), mid = 0.5 * (a + b);
  const double half_span = 0.5 * (b - a);
  const ObstaclePose p = m.predict(mid);
  *pose = Eigen::Isometry3d::Identity();
  pose->linear() = p.orientation.normalized().toRotationMatrix();
  pose->translation() = p.position;
  // The centre travels half_span * v either way from the middle: along each box axis, its projection.
  const Eigen::Vector3d travel = (pose->linear().transpose() * m.velocity).cwiseAbs() * half_span;
  // The box turns by at most this from its middle pose (plus its uncertainty); no point of it moves farther than its
  // radius times that angle.
  // An oscillating obstacle (envelope_* zero otherwise): anywhere in the range of its recent positions, at any of
  // its recent turns.
  const double turn = std::min(M_PI, m.angular_velocity.norm() * half_span + sigmas_ * m.rotationSigma(b) +
                                         m.rotationAllowance(b) + m.envelope_rotation);
  const double reach = o.half_extents.norm() * 2.0 * std::sin(0.5 * turn);
  const Eigen::Vector3d range = pose->linear().transpose().cwiseAbs() * m.envelope_half;
  *half = o.half_extents + travel + range +
          Eigen::Vector3d::Constant(reach + sigmas_ * m.positionSigma(b) + m.positionAllowance(b));
}

bool MovingObstacles::boxMayTouch(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half, double t_begin,
                                  double t_end) const {
  for (const MovingObstacle& o : obstacles_) {
    Eigen::Isometry3d op;
    Eigen::Vector3d oh;
    sweptBox(o, t_begin, t_end, &op, &oh);
    if (boxesOverlap(pose, half, op, oh)) return true;
  }
  return false;
}

}  // namespace replan
