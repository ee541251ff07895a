/// @file
/// rviz markers for the environment and the swept volumes. ROS types: part of replan_planner, not the core.
#pragma once

#include <octomap/OcTree.h>
#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>
#include <vector>

#include "replan_core/swept_volume/swept_volume_checker.h"

namespace replan {

/// The occupied cells of `tree` that can be seen, one CUBE_LIST marker per octree depth (id = depth), coloured by
/// height like octomap_server. A cell whose six face neighbours are all occupied lies inside an obstacle and is left
/// out: drawing it costs rviz as much as a visible one (a software renderer most). Depths without cells get a DELETE
/// marker so that stale cubes disappear in rviz.
visualization_msgs::MarkerArray occupiedCellMarkers(const octomap::OcTree& tree, const std::string& frame_id,
                                                    const ros::Time& stamp, const std::string& ns = "occupied_cells");

/// The boxes of a swept volume (e.g. SweptVolumeChecker::stepPieces()) as one LINE_LIST of their edges.
visualization_msgs::Marker sweptVolumeMarker(const std::vector<PieceHit>& pieces, const std::string& frame_id,
                                             const ros::Time& stamp, const std::string& ns, int id,
                                             const std::array<float, 4>& rgba = {0.2f, 0.6f, 1.0f, 0.35f});

/// One LINE_LIST per step (id = its index in `steps`) in `slots` ids: the ids no step fills get a DELETE, so that
/// the volumes of finished steps disappear in rviz when fewer steps remain. Steps beyond `slots` are left out.
visualization_msgs::MarkerArray sweptVolumeMarkers(const std::vector<std::vector<PieceHit>>& steps, int slots,
                                                   const std::string& frame_id, const ros::Time& stamp,
                                                   const std::string& ns);

/// The colliding piece as a solid red CUBE.
visualization_msgs::Marker collisionMarker(const PieceHit& hit, const std::string& frame_id, const ros::Time& stamp,
                                           const std::string& ns, int id);

}  // namespace replan
