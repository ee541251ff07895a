#include "replan_planner/environment_markers.h"

#include <algorithm>
#include <cmath>

#include "replan_ros/geometry_conversions.h"

namespace replan {

namespace {

std_msgs::ColorRGBA heightColour(double z, double z_min, double z_max) {
  // Hue from blue (low) to red (high), as octomap_server's height map.
  const double h = std::clamp((z - z_min) / std::max(1e-6, z_max - z_min), 0.0, 1.0) * 0.8;
  const double hue = (0.8 - h) * 6.0;
  const int i = static_cast<int>(std::floor(hue)) % 6;
  const double f = hue - std::floor(hue);
  double r = 0, g = 0, b = 0;
  switch (i) {
    case 0:
      r = 1;
      g = f;
      break;
    case 1:
      r = 1 - f;
      g = 1;
      break;
    case 2:
      g = 1;
      b = f;
      break;
    case 3:
      g = 1 - f;
      b = 1;
      break;
    case 4:
      r = f;
      b = 1;
      break;
    default:
      r = 1;
      b = 1 - f;
      break;
  }
  std_msgs::ColorRGBA c;
  c.r = static_cast<float>(r);
  c.g = static_cast<float>(g);
  c.b = static_cast<float>(b);
  c.a = 1.0f;
  return c;
}

/// A marker's identity (frame, stamp, namespace, id), its type and action, and an identity pose.
visualization_msgs::Marker marker(const std::string& frame_id, const ros::Time& stamp, const std::string& ns, int id,
                                  int32_t type, int32_t action) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = action;
  m.pose.orientation.w = 1.0;
  return m;
}

/// Whether the leaf at `it` has a face that can be seen: a finest-resolution cell just across one of its six faces
/// is free, unknown or outside the tree (a coarse leaf's face is checked cell by cell).
bool exposed(const octomap::OcTree& tree, const octomap::OcTree::leaf_iterator& it) {
  const double res = tree.getResolution(), size = it.getSize();
  const int n = std::max(1, static_cast<int>(std::lround(size / res)));
  const octomap::point3d c = it.getCoordinate();
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int sign = -1; sign <= 1; sign += 2)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          octomap::point3d q = c;
          q(axis) += static_cast<float>(sign * 0.5 * (size + res));
          q(u) += static_cast<float>((i + 0.5) * res - 0.5 * size);
          q(v) += static_cast<float>((j + 0.5) * res - 0.5 * size);
          const octomap::OcTreeNode* node = tree.search(q);
          if (node == nullptr || !tree.isNodeOccupied(node)) return true;
        }
  }
  return false;
}

}  // namespace

visualization_msgs::MarkerArray occupiedCellMarkers(const octomap::OcTree& tree, const std::string& frame_id,
                                                    const ros::Time& stamp, const std::string& ns) {
  const unsigned depth = tree.getTreeDepth();
  visualization_msgs::MarkerArray out;
  out.markers.resize(depth + 1);
  double z_min = 1e30, z_max = -1e30;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    z_min = std::min(z_min, static_cast<double>(it.getZ()));
    z_max = std::max(z_max, static_cast<double>(it.getZ()));
  }
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it) || !exposed(tree, it)) continue;
    auto& m = out.markers[it.getDepth()];
    m.points.push_back(toPointMsg(Eigen::Vector3d(it.getX(), it.getY(), it.getZ())));
    m.colors.push_back(heightColour(it.getZ(), z_min, z_max));
  }
  for (unsigned d = 0; d <= depth; ++d) {
    auto& m = out.markers[d];
    visualization_msgs::Marker head =
        marker(frame_id, stamp, ns, static_cast<int>(d), visualization_msgs::Marker::CUBE_LIST,
               m.points.empty() ? visualization_msgs::Marker::DELETE : visualization_msgs::Marker::ADD);
    head.points.swap(m.points);
    head.colors.swap(m.colors);
    m = std::move(head);
    const double size = tree.getNodeSize(d);
    m.scale.x = m.scale.y = m.scale.z = size;
    m.color.a = 1.0f;
  }
  return out;
}

visualization_msgs::Marker sweptVolumeMarker(const std::vector<PieceHit>& pieces, const std::string& frame_id,
                                             const ros::Time& stamp, const std::string& ns, int id,
                                             const std::array<float, 4>& rgba) {
  visualization_msgs::Marker m =
      marker(frame_id, stamp, ns, id, visualization_msgs::Marker::LINE_LIST, visualization_msgs::Marker::ADD);
  m.scale.x = 0.003;
  m.color.r = rgba[0];
  m.color.g = rgba[1];
  m.color.b = rgba[2];
  m.color.a = rgba[3];
  for (const auto& p : pieces) {
    Eigen::Vector3d c[8];
    for (int i = 0; i < 8; ++i)
      c[i] = p.pose * Eigen::Vector3d(i & 1 ? p.half_extents.x() : -p.half_extents.x(),
                                      i & 2 ? p.half_extents.y() : -p.half_extents.y(),
                                      i & 4 ? p.half_extents.z() : -p.half_extents.z());
    // The 12 edges: corner pairs differing in one bit.
    for (int i = 0; i < 8; ++i)
      for (int bit = 1; bit < 8; bit <<= 1)
        if (!(i & bit)) {
          m.points.push_back(toPointMsg(c[i]));
          m.points.push_back(toPointMsg(c[i | bit]));
        }
  }
  return m;
}

visualization_msgs::MarkerArray sweptVolumeMarkers(const std::vector<std::vector<PieceHit>>& steps, int slots,
                                                   const std::string& frame_id, const ros::Time& stamp,
                                                   const std::string& ns) {
  visualization_msgs::MarkerArray arr;
  for (int id = 0; id < slots; ++id) {
    if (id < static_cast<int>(steps.size())) {
      arr.markers.push_back(sweptVolumeMarker(steps[id], frame_id, stamp, ns, id));
      continue;
    }
    arr.markers.push_back(
        marker(frame_id, stamp, ns, id, visualization_msgs::Marker::LINE_LIST, visualization_msgs::Marker::DELETE));
  }
  return arr;
}

visualization_msgs::Marker collisionMarker(const PieceHit& hit, const std::string& frame_id, const ros::Time& stamp,
                                           const std::string& ns, int id) {
  visualization_msgs::Marker m =
      marker(frame_id, stamp, ns, id, visualization_msgs::Marker::CUBE, visualization_msgs::Marker::ADD);
  const Eigen::Quaterniond q(hit.pose.linear());
  m.pose.position = toPointMsg(hit.pose.translation());
  m.pose.orientation.x = q.x();
  m.pose.orientation.y = q.y();
  m.pose.orientation.z = q.z();
  m.pose.orientation.w = q.w();
  m.scale.x = 2.0 * hit.half_extents.x();
  m.scale.y = 2.0 * hit.half_extents.y();
  m.scale.z = 2.0 * hit.half_extents.z();
  m.color.r = 1.0f;
  m.color.a = 0.8f;
  m.text = hit.link;
  return m;
}

}  // namespace replan
