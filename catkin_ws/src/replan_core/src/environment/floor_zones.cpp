#include "replan_core/environment/floor_zones.h"

#include <algorithm>
#include <cmath>

namespace replan {

namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

bool segmentsIntersect(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2, const Eigen::Vector2d& q1,
                       const Eigen::Vector2d& q2) {
  const double d1 = cross(q2 - q1, p1 - q1), d2 = cross(q2 - q1, p2 - q1);
  const double d3 = cross(p2 - p1, q1 - p1), d4 = cross(p2 - p1, q2 - p1);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto on = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p, double d) {
    return d == 0.0 && std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
           std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
  };
  return on(q1, q2, p1, d1) || on(q1, q2, p2, d2) || on(p1, p2, q1, d3) || on(p1, p2, q2, d4);
}

bool insidePolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d &a = poly[i], &b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

}  // namespace

MapStatus FloorZones::setZone(const FloorZone& zone, std::string* error) {
  if (zone.id.empty()) {
    if (error) *error = "floor zone id is empty";
    return MapStatus::kEmptyId;
  }
  if (zone.polygon.size() < 3) {
    if (error) *error = "floor zone '" + zone.id + "' needs at least 3 vertices";
    return MapStatus::kDegenerateShape;
  }
  double area2 = 0.0;
  for (size_t i = 0; i < zone.polygon.size(); ++i) {
    if (!zone.polygon[i].allFinite()) {
      if (error) *error = "floor zone '" + zone.id + "' has a NaN or inf vertex";
      return MapStatus::kNonFinitePose;
    }
    area2 += cross(zone.polygon[i], zone.polygon[(i + 1) % zone.polygon.size()]);
  }
  if (std::abs(area2) < 1e-10) {
    if (error) *error = "floor zone '" + zone.id + "' has zero area";
    return MapStatus::kDegenerateShape;
  }
  for (auto& z : zones_)
    if (z.id == zone.id) {
      z = zone;
      return MapStatus::kOk;
    }
  zones_.push_back(zone);
  return MapStatus::kOk;
}

MapStatus FloorZones::removeZone(const std::string& id) {
  const auto it = std::find_if(zones_.begin(), zones_.end(), [&](const FloorZone& z) { return z.id == id; });
  if (it == zones_.end()) return MapStatus::kUnknownObstacle;
  zones_.erase(it);
  return MapStatus::kOk;
}

bool FloorZones::soleTouches(const Pose2D& sole, double length, double width, std::string* zone_id) const {
  const double c = std::cos(sole.yaw), s = std::sin(sole.yaw);
  const Eigen::Vector2d ux(c, s), uy(-s, c), o = sole.position();
  const std::vector<Eigen::Vector2d> rect = {
      o + 0.5 * length * ux + 0.5 * width * uy, o - 0.5 * length * ux + 0.5 * width * uy,
      o - 0.5 * length * ux - 0.5 * width * uy, o + 0.5 * length * ux - 0.5 * width * uy};
  for (const auto& z : zones_) {
    bool hit = insidePolygon(z.polygon, o) || insidePolygon(rect, z.polygon[0]);
    for (size_t i = 0; i < z.polygon.size() && !hit; ++i)
      for (size_t j = 0; j < 4 && !hit; ++j)
        hit = segmentsIntersect(z.polygon[i], z.polygon[(i + 1) % z.polygon.size()], rect[j], rect[(j + 1) % 4]);
    if (hit) {
      if (zone_id) *zone_id = z.id;
      return true;
    }
  }
  return false;
}

}  // namespace replan
