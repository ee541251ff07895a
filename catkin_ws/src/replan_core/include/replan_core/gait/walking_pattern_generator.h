/// @file
/// The walking pattern generator: footsteps Ψᴺ → φ_lower(t), one sample per cycle.
///
/// ZMP reference from the footsteps, CoM by Kajita's preview control on the cart-table model, swing-foot
/// trajectories, waist pose and leg IK. Every trajectory ends at rest. A trajectory can be regenerated
/// from any future sample with a new footstep suffix (splice), continuous in joints and CoM state.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "replan_core/gait/gait_parameters.h"
#include "replan_core/gait/lower_body_trajectory.h"
#include "replan_core/model/robot_config.h"

namespace replan {

enum class GaitStatus {
  kOk,
  kEmptySequence,     ///< no footstep to walk
  kNonFinite,         ///< NaN or inf in the initial state or a footstep
  kUnreachableStep,   ///< a step outside the reach of the legs, or feet overlapping
  kIkFailed,          ///< IK did not converge at some sample
  kJointLimits,       ///< IK converged outside the joint limits
  kBadSpliceIndex,    ///< k₀ outside the trajectory, or before a step that cannot be changed any more
  kBadParameters,
};
const char* toString(GaitStatus s);

/// The state the walk starts from: both soles on the floor, and the CoM state.
struct WalkState {
  Pose2D feet[2];  ///< sole centres on the floor, by Side
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_acceleration = Eigen::Vector3d::Zero();
};

class WalkingPatternGenerator {
 public:
  WalkingPatternGenerator(std::shared_ptr<const Robot> robot, const GaitParameters& params);

  const Robot& robot() const { return *robot_; }
  const GaitParameters& parameters() const { return params_; }

  /// A standing state: feet at the config's separation around `centre`, CoM at rest above them.
  WalkState standingState(const Pose2D& centre) const;

  /// Generates the walk from `initial` through `steps` (each step: the foot that lands and where), ending at
  /// rest. The first sample has index `start_index`. Not real-time safe (allocates).
  GaitStatus generate(const WalkState& initial, const std::vector<Footstep>& steps, int64_t start_index,
                      LowerBodyTrajectory* out, std::string* error) const;

  /// Regenerates `current` from cycle k0 on: steps whose swing began before k0 are kept, `new_steps` replace all
  /// later ones. The result starts at k0 and is continuous with `current` at k0 in joints and in CoM position,
  /// velocity and acceleration. An empty `new_steps` brings the feet together and stops.
  GaitStatus splice(const LowerBodyTrajectory& current, int64_t k0, const std::vector<Footstep>& new_steps,
                    LowerBodyTrajectory* out, std::string* error) const;

 private:
  struct Impl;
  std::shared_ptr<const Robot> robot_;
  GaitParameters params_;
  std::shared_ptr<const Impl> impl_;  ///< preview gains, computed once from the Riccati equation
};

}  // namespace replan
