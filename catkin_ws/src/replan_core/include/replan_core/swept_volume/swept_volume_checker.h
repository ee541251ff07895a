/// @file
/// The planner's step check: is action a, taken from support sole s after previous action p, free in the
/// current map? One FCL query per volume in free space; where a half's coarse volume collides, its fine volume
/// (the second level, swept_volume_set.h) decides; on a collision, the earliest colliding piece of the fine volume.
#pragma once

#include <fcl/geometry/octree/octree.h>

#include <memory>
#include <string>

#include "replan_core/swept_volume/swept_volume_set.h"

namespace replan {

enum class StepCheck {
  kFree,
  kCollision,
  kUnknownAction,  ///< action or previous action not in the set
  kNonFinitePose,
};
const char* toString(StepCheck c);

/// The piece that collided, in the world frame, for visualization and the planner's status.
struct PieceHit {
  StepPhase phase = StepPhase::kUp;
  std::string link;      ///< the link whose sweep the piece holds
  float t_begin = 0.0f;  ///< s since the lift-off of the step (up) or of this action's swing (down)
  float t_end = 0.0f;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< box centre and axes, world
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
};

/// A test of one placed piece of a step's volume against something other than the map (moving obstacles): the box
/// (world frame) and the time window it holds its link over, s since the step's lift-off.
class PieceTest {
 public:
  virtual ~PieceTest() = default;
  virtual bool touches(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half_extents, double t_begin,
                       double t_end) const = 0;
};

/// Counters, readable from any thread.
struct CheckCounters {
  uint64_t checks = 0, collisions = 0, fcl_queries = 0;
  /// Halves whose coarse volume collided and whose fine volume was checked, and those the fine volume found free
  uint64_t refinements = 0, refined_free = 0;
};

class SweptVolumeChecker {
 public:
  /// `tree` is the map's live FCL octree (OccupancyMap::fclTree()); checks see every later map update.
  SweptVolumeChecker(std::shared_ptr<const SweptVolumeSet> set, std::shared_ptr<const fcl::OcTree<double>> tree);

  const SweptVolumeSet& set() const { return *set_; }
  /// Whether the fine volumes decide where the coarse ones collide (the default); off, the coarse volumes alone
  /// answer, as before the second level (for benchmarks and tests that compare the two).
  void setRefine(bool on) { refine_ = on; }

  /// Checks the step that lands `action` from support sole `support` (floor pose of the support foot on side
  /// `support_side`), the feet having been placed by `previous_action` (ActionSet::standingAction() for a
  /// walk's first step). A crossing prep or lead action is checked against its own volume only (swept_volume_set.h).
  /// Sets `hit` (when given) to the earliest colliding piece. No allocation unless `hit`
  /// is set and a collision is found; not thread-safe per instance (use one checker per thread).
  StepCheck check(const Pose2D& support, Side support_side, int previous_action, int action,
                  PieceHit* hit = nullptr) const;

  /// Checks the first half of any step from `support`, lift-off to apex, the feet placed by `previous_action`:
  /// the half-volume that does not depend on the next action. kCollision means that no step at all can leave this
  /// stance. Same allocation and threading contract as check().
  StepCheck checkLiftOff(const Pose2D& support, Side support_side, int previous_action) const;

  /// Checks the second half only, apex to touch-down and the double support after: check() for a stance whose
  /// checkLiftOff() was free on the current map. Same allocation and threading contract as check().
  StepCheck checkLanding(const Pose2D& support, Side support_side, int action) const;

  /// Does one volume of the set, placed on `support`, touch an occupied cell? True for a non-finite support.
  /// For benchmarks and tests that look at one half of a step; same contract as check(), counters aside.
  bool collides(const VolumeRange& volume, const Pose2D& support, Side support_side) const;

  /// Does `test` accept any piece of the step's volume (both halves, as check() takes them) placed on `support`?
  /// Stops at the first. No allocation; same threading contract as check().
  bool anyStepPiece(const Pose2D& support, Side support_side, int previous_action, int action,
                    const PieceTest& test) const;

  /// The world boxes of a step's coarse volume (both halves), for visualization.
  void stepPieces(const Pose2D& support, Side support_side, int previous_action, int action,
                  std::vector<PieceHit>* pieces) const;

  const CheckCounters& counters() const { return counters_; }

 private:
  bool volumeCollides(const VolumeRange& range, const Eigen::Isometry3d& support, bool mirror, int* piece) const;
  /// A half: its coarse volume, then its fine one where the coarse one collides (when refining and it has one). Sets
  /// `piece` (when given) to the earliest colliding piece, an index into the set's pieces.
  bool halfCollides(const VolumeRange& coarse, const VolumeRange& fine, const Eigen::Isometry3d& support, bool mirror,
                    int* piece) const;
  /// anyStepPiece() for one volume.
  bool anyPiece(const VolumeRange& range, const Eigen::Isometry3d& support, bool mirror, const PieceTest& test) const;
  /// FCL's answer for one piece (world pose).
  bool pieceCollides(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half_extents) const;
  PieceHit worldPiece(const VolumePiece& p, const Eigen::Isometry3d& support, bool mirror) const;
  /// The two volumes a step sweeps, as check() takes them (a crossing prep or lead: its own volume alone); false for
  /// an unknown action.
  bool stepVolumes(int previous_action, int action, const VolumeRange** up, const VolumeRange** down) const;
  /// The fine volumes of those halves (empty ranges where none).
  void fineStepVolumes(int previous_action, int action, const VolumeRange** up, const VolumeRange** down) const;

  std::shared_ptr<const SweptVolumeSet> set_;
  std::shared_ptr<const fcl::OcTree<double>> tree_;
  mutable CheckCounters counters_;
  bool refine_ = true;
};

}  // namespace replan
