/// @file
/// The precomputed swept volumes of a dense action set, as stored on disk and checked by the planner.
///
/// A step (previous action p, action a) from support sole s sweeps up(pose of p) ∪ down(a), both in the
/// frame of s:
/// - down(a): the second half of a's swing, from the apex to touch-down, then the double support before the
///   next lift-off — union over the contexts of neighbouring steps (previous and next step at the extremes
///   of the action set);
/// - up(pose): the first half of the next swing, lift-off to apex, when the feet stand at `pose` — union
///   over next steps at the extremes of the action set and every apex level.
/// This is the half-step split (docs/DESIGN.md, "Swept volumes") applied to our gait: each half depends on one relative
/// foot pose. With SweptVolumeParameters::fine_piece_travel > 0, each regular half is stored twice, over the same
/// context walks: a coarse volume (whole links, 5 cm windows) that clears a step in free space with few queries, and
/// a fine one (leg links cut into segments, 2 cm windows) that decides where the coarse one collides. Both hold the
/// sampled motion with the margin, so either alone is conservative and a half is free when either is. A crossing prep
/// or lead action (action_set.h) is the exception: its down volume holds its whole swing, lift-off to the next
/// lift-off, and its step is down(a) alone; the up volume of its pose covers only the actions that may follow it (a
/// lead after a prep, a trail after a lead).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "replan_core/action_set/action_set.h"
#include "replan_core/swept_volume/volume_piece.h"

namespace replan {

struct SweptVolumeParameters {
  double margin = 0.015;  ///< m added around every piece, on top of the measured sampling allowance
  /// m, margin of the upper-body links instead. They ride on the waist, whose position depends on the steps around
  /// (the preview sees 1.6 s ahead) and on their timing more than the context walks span, and the hands sit far out:
  /// in walks whose swings the gait stretches at the joints' speed limits (the context walks never stretch one), the
  /// hands stick out of their pieces by up to 1.8 cm beyond a 1.5 cm margin (docs/BENCHMARKS.md, 2026-12-25)
  double upper_body_margin = 0.04;
  /// s, sampling of the gait's motion when building; the largest point travel between two samples is added to
  /// every piece, so a coarser period stays conservative and only costs tightness
  double sample_period = 0.0025;
  double piece_travel = 0.05;  ///< m, a new piece starts when a link point has moved this far
  /// m, the same for the volumes of the crossing family: they pass a bar with a few cm to spare, where
  /// a 5 cm piece of the lifting foot or the descending shank, tilted, would reach the bar itself
  double crossing_piece_travel = 0.02;
  /// m, the crossing family's volumes bound the leg links cut into segments this long at most
  /// (RobotBodies::segmented): the landing shank turns about the ankle while the body comes over the bar, and one box
  /// over its whole length reached down to the bar's top behind the heel. 0: whole links.
  double crossing_segment_length = 0.09;
  /// m, piece travel of the fine volumes (the second level, checked only where the coarse volume collides); 0: no
  /// fine volumes. Off by default: measured on hrp2c, they clear 8 % of the free steps the coarse volumes refuse (5 %
  /// near obstacles), for 1.4 times the precompute's CPU and 5.5 times the memory (docs/BENCHMARKS.md, 2026-12-25)
  double fine_piece_travel = 0.0;
  /// m, the fine volumes bound the leg links cut into segments this long at most (RobotBodies::segmented); 0: whole
  double fine_segment_length = 0.09;
  /// Longest window of a fine volume, in phase of its half-step (1 spans it): the first context walk may barely move
  /// a link that others move far (a step in place first), and its one window would then hold all of their motion
  double fine_window_phase = 0.1;
  int leaf_pieces = 2;  ///< pieces per AABB-tree leaf
  int threads = 2;      ///< precompute workers
  bool validate(std::string* error) const;
};

enum class SweptVolumeStatus {
  kOk,
  kCacheMiss,     ///< no cache file for this content hash
  kCacheCorrupt,  ///< a cache file that does not parse or does not match its hash
  kIoError,
  kBadParameters,
  kGaitFailed,  ///< the gait could not walk the context steps needed for a volume
  kEmptyActionSet,
};
const char* toString(SweptVolumeStatus s);

class SweptVolumeSet {
 public:
  /// Bumped whenever the layout or the way volumes are computed changes.
  /// 4: the gait's obstacle steps (lift-traverse-lower); 5: down volumes cover x as the last step before a stop;
  /// 6: the crossing family (pose kinds and the lead's rule stored; a lead action's down volume is its whole swing).
  /// 7: the crossing volumes bound segmented leg links (crossing_segment_length).
  /// 8: the fine volumes of every regular half (second level), and their parameters.
  /// 9: a mesh link's segments bound the part of its convex hull they cut out, not a slice of the hull's box.
  static constexpr uint32_t kFormatVersion = 9;
  /// Deepest leaf of a volume's tree (the root at depth 0). addVolume() builds balanced trees, far shallower;
  /// load() rejects deeper ones, so that the checker's fixed-size search stack always suffices.
  static constexpr int kMaxTreeDepth = 40;

  const ActionSet& actions() const { return actions_; }
  const SweptVolumeParameters& parameters() const { return params_; }
  uint64_t contentHash() const { return content_hash_; }
  const std::vector<std::string>& linkNames() const { return link_names_; }

  const VolumeRange& upVolume(int pose_index) const { return up_[static_cast<size_t>(pose_index)]; }
  const VolumeRange& downVolume(int action) const { return down_[static_cast<size_t>(action)]; }
  /// The fine volumes of the same halves (the second level); empty ranges where a half has none (a crossing action's
  /// volumes are already fine, and sets assembled by tests may have none).
  const VolumeRange& fineUpVolume(int pose_index) const { return fine_up_[static_cast<size_t>(pose_index)]; }
  const VolumeRange& fineDownVolume(int action) const { return fine_down_[static_cast<size_t>(action)]; }
  const std::vector<VolumeNode>& nodes() const { return nodes_; }
  const std::vector<VolumePiece>& pieces() const { return pieces_; }

  /// Bytes held by the whole set (actions, trees, pieces, names).
  size_t memoryUsage() const;

  /// Writes the set to `path` atomically (temporary file, then rename).
  SweptVolumeStatus save(const std::string& path, std::string* error) const;
  /// Reads a set; fails with kCacheCorrupt when the file is damaged or its hash is not `expected_hash`.
  static SweptVolumeStatus load(const std::string& path, uint64_t expected_hash, SweptVolumeSet* set,
                                std::string* error);

  // ---- assembly (used by the builder and by tests that build volumes from given pieces) ----
  void reset(const ActionSet& actions, const SweptVolumeParameters& params, uint64_t content_hash,
             const std::vector<std::string>& link_names);
  /// Stores a volume made of `pieces` (support sole frame) and builds its AABB tree.
  VolumeRange addVolume(std::vector<VolumePiece> pieces);
  void setUpVolume(int pose_index, const VolumeRange& r) { up_[static_cast<size_t>(pose_index)] = r; }
  void setDownVolume(int action, const VolumeRange& r) { down_[static_cast<size_t>(action)] = r; }
  /// Releases the spare capacity the assembly left (the set then holds what a load from the cache holds).
  void shrinkToFit() {
    nodes_.shrink_to_fit();
    pieces_.shrink_to_fit();
  }
  void setFineUpVolume(int pose_index, const VolumeRange& r) { fine_up_[static_cast<size_t>(pose_index)] = r; }
  void setFineDownVolume(int action, const VolumeRange& r) { fine_down_[static_cast<size_t>(action)] = r; }

 private:
  int buildNode(std::vector<VolumePiece>* pieces, int begin, int end, std::vector<VolumeNode>* nodes) const;

  ActionSet actions_;
  SweptVolumeParameters params_;
  uint64_t content_hash_ = 0;
  std::vector<std::string> link_names_;
  std::vector<VolumeRange> up_;    ///< by pose index
  std::vector<VolumeRange> down_;  ///< by action id
  std::vector<VolumeRange> fine_up_, fine_down_;
  std::vector<VolumeNode> nodes_;
  std::vector<VolumePiece> pieces_;
};

/// The corners of a piece's box in its frame (support sole frame, left swing).
void pieceCorners(const VolumePiece& p, Eigen::Vector3d corners[8]);

/// How far `point` (support sole frame, left swing) lies outside the nearest of `pieces`, each shrunk by `shrink` (m)
/// on every side (its margin: how much of it a motion needs); 0 inside one. For tests and benchmarks of the volumes.
double distanceOutside(const Eigen::Vector3d& point, const std::vector<const VolumePiece*>& pieces,
                       double shrink = 0.0);

}  // namespace replan
