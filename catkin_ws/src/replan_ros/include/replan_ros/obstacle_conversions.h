/// @file
/// replan_msgs obstacles and floor zones -> the core's shapes, poses and zones, for every node that fills a map
/// from them (the planner, the audit). Each says why it rejects an entry; nothing here throws.
#pragma once

#include <replan_msgs/FloorZones.h>
#include <replan_msgs/Obstacle3D.h>
#include <replan_msgs/Obstacles3D.h>

#include <string>
#include <vector>

#include "replan_core/environment/floor_zones.h"
#include "replan_core/environment/obstacle_shape.h"
#include "replan_core/environment/world_update.h"

namespace replan {

/// A shape of the message's kind with the sizes it needs (a mesh: a file:// URI or a path, loaded here) and a valid
/// pose; the reason names the obstacle.
bool obstacleFromMsg(const replan_msgs::Obstacle3D& o, ObstacleShape* shape, ObstaclePose* pose, std::string* why);
/// Every entry of a frame (the header is the caller's to check); fails on the first entry obstacleFromMsg rejects,
/// for applyObstacleFrame's rule: a frame is taken whole or not at all.
bool obstacleFrameFromMsg(const replan_msgs::Obstacles3D& msg, ObstacleFrame* frame, std::string* why);
/// The zones with finite vertices; the polygons themselves are checked by FloorZones::setZone.
bool floorZonesFromMsg(const replan_msgs::FloorZones& z, std::vector<FloorZone>* zones, std::string* why);

}  // namespace replan
