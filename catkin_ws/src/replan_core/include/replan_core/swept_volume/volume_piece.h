/// @file
/// The stored form of a swept volume: oriented boxes in the support sole frame, under a small AABB tree.
/// FCL checks each box against the fcl::OcTree with its exact box/box test; the tree lets one query
/// clear a whole volume in free space.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

namespace replan {

/// Which part of a step a piece belongs to (the half-step split, docs/DESIGN.md "Swept volumes").
enum class StepPhase : uint8_t {
  kUp = 0,    ///< lift-off to swing apex; depends on the pose the previous action left the feet in
  kDown = 1,  ///< apex to touch-down and the double support after; depends on the action
};
const char* toString(StepPhase p);

/// An oriented box holding one link over a time window, margin included. Support sole frame, left swing.
/// Plain arrays, not Eigen members, so that pieces are trivially copyable and stored as raw bytes.
struct VolumePiece {
  float c[3] = {0, 0, 0};     ///< centre
  float q[4] = {0, 0, 0, 1};  ///< orientation quaternion x y z w
  float h[3] = {0, 0, 0};     ///< half extents
  float t_begin = 0.0f;       ///< s since lift-off of the step the piece belongs to
  float t_end = 0.0f;
  int16_t link = -1;  ///< index into SweptVolumeSet::linkNames()
  StepPhase phase = StepPhase::kUp;
  uint8_t pad = 0;

  Eigen::Vector3d centre() const { return {c[0], c[1], c[2]}; }
  Eigen::Matrix3d rotation() const { return Eigen::Quaterniond(q[3], q[0], q[1], q[2]).toRotationMatrix(); }
  Eigen::Vector3d halfExtents() const { return {h[0], h[1], h[2]}; }
  void set(const Eigen::Vector3d& centre, const Eigen::Quaterniond& orientation, const Eigen::Vector3d& half) {
    for (int i = 0; i < 3; ++i) {
      c[i] = static_cast<float>(centre[i]);
      h[i] = static_cast<float>(half[i]);
    }
    const Eigen::Quaterniond n = orientation.normalized();
    q[0] = static_cast<float>(n.x());
    q[1] = static_cast<float>(n.y());
    q[2] = static_cast<float>(n.z());
    q[3] = static_cast<float>(n.w());
  }
};

/// A node of a volume's AABB tree (support sole frame). Leaves hold a range of pieces.
struct VolumeNode {
  float c[3] = {0, 0, 0};  ///< centre
  float h[3] = {0, 0, 0};  ///< half extents
  float t_min = 0.0f;      ///< earliest t_begin below: lets a search for the first collision stop early
  int32_t left = -1;       ///< child node index (relative to the volume's first node), -1 for a leaf
  int32_t right = -1;
  int32_t first_piece = 0;  ///< leaves: pieces [first_piece, first_piece + piece_count) of the volume
  int32_t piece_count = 0;

  Eigen::Vector3d centre() const { return {c[0], c[1], c[2]}; }
  Eigen::Vector3d halfExtents() const { return {h[0], h[1], h[2]}; }
};

/// Where one volume's nodes and pieces sit in the set's flat arrays. Node 0 of a volume is its root.
struct VolumeRange {
  uint32_t first_node = 0, node_count = 0;
  uint32_t first_piece = 0, piece_count = 0;
};

}  // namespace replan
