#include "replan_core/environment/world_update.h"

#include <set>

namespace replan {

namespace {

constexpr double kSamePosition = 1e-6;  // m
constexpr double kSameAngle = 1e-6;     // rad

MapStatus validateFrame(const ObstacleFrame& frame, std::string* error) {
  std::set<std::string> seen;
  for (const ObstacleEntry& e : frame) {
    if (e.id.empty()) {
      *error = "obstacle without id";
      return MapStatus::kEmptyId;
    }
    if (!seen.insert(e.id).second) {
      *error = "obstacle id '" + e.id + "' appears twice";
      return MapStatus::kDuplicateId;
    }
    MapStatus st = validateShape(e.shape, error);
    if (st == MapStatus::kOk) st = validatePose(e.pose, error);
    if (st != MapStatus::kOk) {
      *error = "obstacle '" + e.id + "': " + *error;
      return st;
    }
  }
  return MapStatus::kOk;
}

bool samePose(const ObstaclePose& a, const ObstaclePose& b) {
  return (a.position - b.position).norm() < kSamePosition &&
         a.orientation.normalized().angularDistance(b.orientation.normalized()) < kSameAngle;
}

}  // namespace

ObstacleFrameResult applyObstacleFrame(const ObstacleFrame& frame, double teleport_distance, OccupancyMap* map) {
  ObstacleFrameResult r;
  r.status = validateFrame(frame, &r.error);
  if (r.status != MapStatus::kOk) return r;
  std::set<std::string> listed;
  for (const ObstacleEntry& e : frame) {
    listed.insert(e.id);
    const ObstaclePose* last = map->obstaclePose(e.id);
    if (last && samePose(*last, e.pose)) continue;
    const double jump = last ? (last->position - e.pose.position).norm() : 0.0;
    UnplacedObstacle u{e.id, MapStatus::kOk, ""};
    u.status = map->setObstacle(e.id, e.shape, e.pose, nullptr, &u.error);
    if (u.status != MapStatus::kOk) {
      r.unplaced.push_back(u);
      continue;
    }
    if (jump > teleport_distance) r.teleported.push_back({e.id, jump});
    r.changed = true;
  }
  for (const std::string& id : map->obstacleIds()) {
    if (listed.count(id)) continue;
    map->removeObstacle(id);
    r.changed = true;
  }
  return r;
}

MapStatus applyFloorZones(const std::vector<FloorZone>& zones, FloorZones* zones_out, std::string* error) {
  FloorZones next;
  for (const FloorZone& z : zones) {
    std::string why;
    const MapStatus st = next.setZone(z, &why);
    if (st != MapStatus::kOk) {
      if (error) *error = "floor zone '" + z.id + "': " + why;
      return st;
    }
  }
  *zones_out = next;
  return MapStatus::kOk;
}

}  // namespace replan
