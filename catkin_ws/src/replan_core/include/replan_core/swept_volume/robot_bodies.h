/// @file
/// The robot's collision bodies as the swept-volume code sees them, and its configuration at any instant of a
/// φ_lower trajectory (the 5 ms samples interpolated: joints and base position linearly, base orientation by
/// slerp — the motion the controller's servos follow between two commands).
#pragma once

#include <fcl/geometry/collision_geometry.h>

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "replan_core/gait/lower_body_trajectory.h"
#include "replan_core/model/robot_config.h"

namespace replan {

struct RobotBody {
  int link = -1;  ///< index into RobotModel::links()
  std::string name;
  bool lower_body = false;  ///< base link or a leg chain link; the rest is the upper body at fixed posture
  int source = -1;          ///< index of the whole body this one is part of (RobotBodies::segmented), else its own
  /// Corners of each collision primitive's bounding box, link frame: their convex hull holds the link. A mesh's box
  /// is the tight oriented box of its convex hull (tightBox).
  std::vector<Eigen::Vector3d> corners;
  /// Centre and axes of each of those boxes (8 corners each, in order), link frame.
  std::vector<Eigen::Isometry3d> box_frames;
  /// The exact primitives as FCL shapes (a mesh: its convex hull, fcl::Convex), with their poses in the link frame.
  std::vector<std::shared_ptr<fcl::CollisionGeometry<double>>> shapes;
  std::vector<Eigen::Isometry3d> shape_origins;
};

class RobotBodies {
 public:
  /// Every link with collision geometry. A mesh (its resolved file: CollisionGeometry::mesh_path) counts as its
  /// convex hull; a mesh that cannot be read or has no volume makes `error` say so.
  static bool fromRobot(std::shared_ptr<const Robot> robot, RobotBodies* out, std::string* error);

  /// The bodies the swept volumes bound: every lower-body primitive longer than `max_length` along an axis of its
  /// box is cut across that axis into equal segments of at most `max_length`, each a body of its own (same link and
  /// name, corners only: no exact shapes; a mesh's segment is the box of the part of its convex hull between the
  /// cuts). A long link that turns about one end (the shank about the ankle) sweeps a fan, and one box per instant
  /// window bounds the whole fan: near the turning end the segments stay tight. Other bodies are kept whole.
  /// `max_length` <= 0 keeps every body.
  RobotBodies segmented(double max_length) const;

  /// Every exact shape grown by `margin` (m) on all sides: a box's extents by 2 margin, a cylinder's radius by margin
  /// and its height by 2 margin, a sphere's radius by margin; the real geometry within `margin` of an obstacle then
  /// collides (for measuring clearances with the exact check). False, `error` saying which, for a mesh's convex hull.
  bool inflated(double margin, RobotBodies* out, std::string* error) const;

  const Robot& robot() const { return *robot_; }
  const std::vector<RobotBody>& bodies() const { return bodies_; }
  /// The body that is this one's mirror image in the sagittal plane (itself for a centre link), found from
  /// the geometry of the standing robot, not from names.
  int mirrorBody(int body) const { return mirror_[static_cast<size_t>(body)]; }

  /// World poses of all model links at time t (s since samples[0]); t is clamped into the trajectory.
  /// Real-time safe once `link_poses` and `q` have their size.
  void linkPosesAt(const LowerBodyTrajectory& traj, double t, std::vector<Eigen::Isometry3d>* link_poses,
                   Eigen::VectorXd* q) const;

 private:
  /// Mirror pairs from the standing posture (see mirrorBody).
  void findMirrors();

  std::shared_ptr<const Robot> robot_;
  std::vector<RobotBody> bodies_;
  std::vector<int> mirror_;
};

}  // namespace replan
