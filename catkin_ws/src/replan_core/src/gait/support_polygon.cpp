#include "replan_core/gait/support_polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace replan {

std::array<Eigen::Vector2d, 4> soleCorners(const Pose2D& foot, double length, double width) {
  const Eigen::Vector2d c = foot.position();
  const Eigen::Vector2d ax(std::cos(foot.yaw), std::sin(foot.yaw));
  const Eigen::Vector2d ay(-ax.y(), ax.x());
  const Eigen::Vector2d hx = 0.5 * length * ax, hy = 0.5 * width * ay;
  return {{c - hx - hy, c + hx - hy, c + hx + hy, c - hx + hy}};
}

std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0.0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0.0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

std::vector<Eigen::Vector2d> supportPolygon(const Pose2D& foot, double length, double width) {
  const auto c = soleCorners(foot, length, width);
  return {c.begin(), c.end()};
}

std::vector<Eigen::Vector2d> supportPolygon(const Pose2D& a, const Pose2D& b, double length, double width) {
  const auto ca = soleCorners(a, length, width), cb = soleCorners(b, length, width);
  std::vector<Eigen::Vector2d> pts(ca.begin(), ca.end());
  pts.insert(pts.end(), cb.begin(), cb.end());
  return convexHull(std::move(pts));
}

double polygonMargin(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  double margin = std::numeric_limits<double>::infinity();
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d e = poly[(i + 1) % n] - a;
    const double len = e.norm();
    if (len <= 0.0) continue;
    // Left of a counter-clockwise edge is inside.
    margin = std::min(margin, (e.x() * (p.y() - a.y()) - e.y() * (p.x() - a.x())) / len);
  }
  return margin;
}

bool solesOverlap(const Pose2D& a, const Pose2D& b, double length, double width, double clearance) {
  const auto ca = soleCorners(a, length + 2.0 * clearance, width + 2.0 * clearance);
  const auto cb = soleCorners(b, length + 2.0 * clearance, width + 2.0 * clearance);
  const double yaws[2] = {a.yaw, b.yaw};
  for (double yaw : yaws) {
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d axis =
          k == 0 ? Eigen::Vector2d(std::cos(yaw), std::sin(yaw)) : Eigen::Vector2d(-std::sin(yaw), std::cos(yaw));
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (int i = 0; i < 4; ++i) {
        const double pa = axis.dot(ca[i]), pb = axis.dot(cb[i]);
        amin = std::min(amin, pa);
        amax = std::max(amax, pa);
        bmin = std::min(bmin, pb);
        bmax = std::max(bmax, pb);
      }
      if (amax < bmin || bmax < amin) return false;
    }
  }
  return true;
}

bool swingCutsThroughStance(const Pose2D& stance, const Pose2D& from, const Pose2D& to, double length, double width) {
  for (double s : {0.25, 0.5, 0.75}) {
    const Pose2D p(from.x + s * (to.x - from.x), from.y + s * (to.y - from.y),
                   wrapAngle(from.yaw + s * wrapAngle(to.yaw - from.yaw)));
    if (solesOverlap(stance, p, length, width, 0.0)) return true;
  }
  return false;
}

}  // namespace replan
