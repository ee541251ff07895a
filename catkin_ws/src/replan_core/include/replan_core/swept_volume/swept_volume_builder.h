/// @file
/// Offline precomputation of the swept volumes from the gait module's actual motion.
///
/// For every landing pose x of the action set and every apex level h, the gait walks the context
/// sequences (p, x@h, n), and (p, x@h) ending at rest (the last step of a walk cut at the replanner's gait
/// horizon): p and n run over the extreme poses of the action set (8 corners of its x/y/θ
/// range; n also over the lowest and highest apex). The volumes take the union over those contexts; the
/// foot trajectory is an interpolation between its end poses, so a step whose neighbours lie inside the
/// action set sweeps (up to the margin) inside that union. A corner context the gait refuses
/// (IK, joint limits) is retried with its steps pulled halfway to the stance, then at the stance; an action
/// the gait cannot walk even then is dropped: every kept action is walkable by the gait.
/// With SweptVolumeParameters::fine_piece_travel > 0, the same instants of the same walks also build each regular
/// half's fine volume (the second level, swept_volume_set.h): no walk of its own.
#pragma once

#include <functional>
#include <string>

#include "replan_core/gait/walking_pattern_generator.h"
#include "replan_core/swept_volume/robot_bodies.h"
#include "replan_core/swept_volume/swept_volume_set.h"

namespace replan {

/// Where the motion comes from: the gait module's standing state and generate(). An interface rather than the
/// generator itself, so that the builder's tests and tools can wrap it (counting, caching).
struct MotionSource {
  std::function<WalkState(const Pose2D& centre)> standing;
  std::function<GaitStatus(const WalkState& initial, const std::vector<Footstep>& steps, LowerBodyTrajectory* out,
                           std::string* error)>
      generate;
  double double_support = 0.1;  ///< s, the gait's double support between swings
  /// Whether the gait lowers the waist around a step of this apex from `swing_start` with the stance sole at
  /// `stance`: the one switch in the gait's motion that depends on where the swing foot starts (the builder covers
  /// both sides of it). Empty: never.
  std::function<bool(const Pose2D& stance, const Pose2D& swing_start, double apex_height)> lowers_waist;
};

/// Binds a walking pattern generator, with its max_swing_slowdown at 1: the context walks never stretch a swing, so
/// that every kept action walks within the joint speed limits in its corner contexts as it is.
MotionSource motionSourceFor(std::shared_ptr<const WalkingPatternGenerator> generator);

struct BuildProgress {
  size_t done = 0, total = 0;  ///< landing poses
  double elapsed_s = 0.0;
};
using BuildProgressCallback = std::function<void(const BuildProgress&)>;

struct BuildReport {
  size_t candidate_actions = 0, kept_actions = 0, kept_poses = 0;
  size_t gait_runs = 0, gait_failures = 0;
  size_t pulled_contexts = 0;       ///< corner contexts the gait refused, walked pulled towards the stance instead
  double sampling_allowance = 0.0;  ///< m, largest point travel between two fine samples (added to every piece)
  double seconds = 0.0;
  int threads = 1;
  /// The octant (octantOrder()) of the candidates' x/y/θ range in which the gait walked no corner pose, when the
  /// build failed there (kGaitFailed); -1 otherwise.
  int failed_octant = -1;
  /// How loadOrBuildSweptVolumes pulled the action set's ranges in to the legs' reach (empty when it did not):
  /// the ranges before and after.
  std::string range_fit;
};

/// The content hash of everything the volumes depend on: URDF and robot-config file contents, gait and
/// action-set and swept-volume parameters, and the format version.
uint64_t sweptVolumeContentHash(const Robot& robot, const GaitParameters& gait, const ActionSetParameters& actions,
                                const SweptVolumeParameters& params);

/// Computes the volumes of `candidates` (typically ActionSet::enumerate()). Progress is reported after each
/// landing pose, from the calling thread's point of view serialized (callback may log).
SweptVolumeStatus buildSweptVolumes(std::shared_ptr<const RobotBodies> bodies, const ActionSet& candidates,
                                    const MotionSource& motion, const SweptVolumeParameters& params,
                                    uint64_t content_hash, const BuildProgressCallback& progress, SweptVolumeSet* out,
                                    BuildReport* report, std::string* error);

/// $REPLAN_CACHE_DIR if set, else $HOME/.cache/replan (else /tmp/replan_cache).
std::string defaultSweptVolumeCacheDir();

/// Loads the set from `cache_dir` when a file for this content hash exists, else builds and stores it.
/// Logs which one happened and how long it took. A build whose candidates leave an octant with no corner the gait
/// walks (a range beyond the robot's legs) is not given up: the ranges are pulled in at that octant's ends, a tenth
/// of their widths at a time, until every octant has one (report->range_fit says how far).
SweptVolumeStatus loadOrBuildSweptVolumes(std::shared_ptr<const RobotBodies> bodies, const GaitParameters& gait,
                                          const ActionSetParameters& action_params, const MotionSource& motion,
                                          const SweptVolumeParameters& params, const std::string& cache_dir,
                                          const BuildProgressCallback& progress, SweptVolumeSet* out,
                                          BuildReport* report, std::string* error);

}  // namespace replan
