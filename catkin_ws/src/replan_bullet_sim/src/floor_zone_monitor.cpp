#include "replan_bullet_sim/floor_zone_monitor.h"

#include <cstdio>

namespace replan {
namespace sim {
namespace {

bool pointInPolygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& poly) {
  bool inside = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

bool segmentsIntersect(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2, const Eigen::Vector2d& q1,
                       const Eigen::Vector2d& q2) {
  const double d1 = cross(q2 - q1, p1 - q1), d2 = cross(q2 - q1, p2 - q1);
  const double d3 = cross(p2 - p1, q1 - p1), d4 = cross(p2 - p1, q2 - p1);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

}  // namespace

bool soleOverlapsPolygon(const Eigen::Isometry3d& sole, double length, double width,
                         const std::vector<Eigen::Vector2d>& polygon) {
  if (polygon.size() < 3) return false;
  const Eigen::Vector2d c = sole.translation().head<2>();
  const Eigen::Vector3d x3 = sole.linear().col(0);
  Eigen::Vector2d ex(x3.x(), x3.y());
  if (ex.norm() < 1e-9) ex = Eigen::Vector2d::UnitX();
  ex.normalize();
  const Eigen::Vector2d ey(-ex.y(), ex.x());
  Eigen::Vector2d corners[4];
  const double sx[4] = {1, -1, -1, 1}, sy[4] = {1, 1, -1, -1};
  for (int k = 0; k < 4; ++k) corners[k] = c + 0.5 * length * sx[k] * ex + 0.5 * width * sy[k] * ey;
  for (const auto& corner : corners) {
    if (pointInPolygon(corner, polygon)) return true;
  }
  for (const auto& v : polygon) {
    const Eigen::Vector2d d = v - c;
    if (std::abs(d.dot(ex)) <= 0.5 * length && std::abs(d.dot(ey)) <= 0.5 * width) return true;
  }
  for (int k = 0; k < 4; ++k) {
    for (size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
      if (segmentsIntersect(corners[k], corners[(k + 1) % 4], polygon[j], polygon[i])) return true;
    }
  }
  return false;
}

FloorZoneMonitor::FloorZoneMonitor(std::vector<FloorZoneSpec> zones, double sole_length, double sole_width)
    : zones_(std::move(zones)), length_(sole_length), width_(sole_width), inside_(2 * zones_.size(), 0) {}

int FloorZoneMonitor::update(double t, const Eigen::Isometry3d soles[2], const bool on_floor[2]) {
  int fresh = 0;
  for (int f = 0; f < 2; ++f) {
    for (size_t z = 0; z < zones_.size(); ++z) {
      char& inside = inside_[f * zones_.size() + z];
      const bool now = on_floor[f] && soleOverlapsPolygon(soles[f], length_, width_, zones_[z].polygon);
      if (now && !inside) {
        ++fresh;
        ++violations_;
        char buf[160];
        std::snprintf(buf, sizeof(buf), "%s foot on %s at t=%.2f s", f == 0 ? "left" : "right", zones_[z].id.c_str(),
                      t);
        log_.emplace_back(buf);
      }
      inside = now;
    }
  }
  return fresh;
}

}  // namespace sim
}  // namespace replan
