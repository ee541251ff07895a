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
  kEmptySequence,    ///< no footstep to walk
  kNonFinite,        ///< NaN or inf in the initial state or a footstep
  kUnreachableStep,  ///< a step outside the reach of the legs (IK, joint position or velocity limits fail somewhere
                     ///< along it), feet overlapping or crossing, or an apex out of range
  kIkFailed,         ///< IK did not converge at a sample outside any new step (kept step, final settle)
  kJointLimits,      ///< joint position or velocity limits violated at a sample outside any new step
  kBadSpliceIndex,   ///< k₀ outside the trajectory, or the trajectory malformed. Which steps are committed is the
                     ///< planner's policy: any k₀ inside the trajectory is accepted
  kBadParameters,
};
const char* toString(GaitStatus s);

/// The state the walk starts from: both soles on the floor (sole centres), and the CoM state. The CoM height must
/// be the cart-table height comHeight() within 2 cm (standingState() gives it); its vertical velocity and
/// acceleration are ignored.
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
  const std::shared_ptr<const Robot>& sharedRobot() const { return robot_; }
  const GaitParameters& parameters() const { return params_; }

  /// A standing state: feet at the config's separation around `centre`, CoM at rest above them.
  WalkState standingState(const Pose2D& centre) const;

  /// Empty when the generator is usable; otherwise why not (the robot or the parameters). generate() and
  /// splice() then return kBadParameters with this reason.
  const std::string& initError() const;
  /// Height of the cart-table CoM above the floor (m): the parameter, or derived from the standing posture.
  double comHeight() const;
  /// Leg joints of the standing posture (left, right), the IK warm start of a fresh walk.
  Vector6d standingPosture(Side side) const;

  /// Reachability of one step, for the action-set builder. The stance foot stands at the origin, the swing foot
  /// starts at `swing_start_in_stance` (the overload without it: beside the stance foot at the config's
  /// separation), and lands at `landing_in_stance`, with swing apex `apex_height` (0: the default). Generates the
  /// whole one-step walk (weight shift, swing, settle; about 500 samples, ~1 ms with the closed-form IK) with
  /// every check of generate(), so kOk here means generate() accepts this step from rest. Thread-safe.
  GaitStatus checkStep(Side swing, const Pose2D& swing_start_in_stance, const Pose2D& landing_in_stance,
                       double apex_height, std::string* error = nullptr) const;
  GaitStatus checkStep(Side swing, const Pose2D& landing_in_stance, double apex_height,
                       std::string* error = nullptr) const;
  /// checkStep(...) == kOk.
  bool isStepReachable(Side swing, const Pose2D& landing_in_stance, double apex_height = 0.0) const;

  /// Generates the walk from `initial` through `steps` (each step: the foot that lands and where its sole centre
  /// lands on the floor), ending at rest. The first sample has index `start_index`. A step with apex_height 0
  /// takes default_apex_height. Fails, with a reason and an empty `out` (its checks still filled), on
  /// non-finite input, an empty sequence, a step that crosses or overlaps the stance foot or that the legs
  /// cannot reach: IK failure, joint position or URDF velocity limits anywhere along it (kUnreachableStep). A swing
  /// whose joints would move faster than their velocity limits is first stretched in time (max_swing_slowdown; the
  /// checks say by how much), so a walk is refused on joint speeds only when that is not enough. Each stretching
  /// round generates the walk again (one round for the planned walks measured: about twice the time).
  /// Not real-time safe (allocates); thread-safe (const). About 2.7 µs of CPU per sample on hrp2c.
  GaitStatus generate(const WalkState& initial, const std::vector<Footstep>& steps, int64_t start_index,
                      LowerBodyTrajectory* out, std::string* error) const;

  /// Regenerates `current` from cycle k0 on: steps whose swing began before k0 are kept, `new_steps` replace all
  /// later ones. The result starts at k0 and is continuous with `current` at k0 in joints and in CoM position,
  /// velocity and acceleration: its first sample is current.at(k0). An empty `new_steps` brings the feet
  /// together (one closing step of the trailing foot unless they stand side by side already) and stops.
  /// When k0 falls in a double support whose support foot the new steps keep, the weight shift and its timing
  /// are kept. With another support foot, the weight shift under way finishes as planned and is followed by a
  /// shift to the new support foot as from rest (initial_double_support); walking on from the final settle
  /// is a start from rest at k0. About 3.5 ms of CPU for a 6-step suffix on hrp2c; thread-safe. On failure `out`
  /// is left empty (a reason in `error`), unless it is `&current`, which then stays as it was.
  GaitStatus splice(const LowerBodyTrajectory& current, int64_t k0, const std::vector<Footstep>& new_steps,
                    LowerBodyTrajectory* out, std::string* error) const;

 private:
  struct Impl;
  std::shared_ptr<const Robot> robot_;
  GaitParameters params_;
  std::shared_ptr<const Impl> impl_;  ///< preview gains, computed once from the Riccati equation
};

/// The generator of robot `robot_name` (a model name or a config path) with the robot's default gait parameters;
/// null, with `error` set, when the robot, its parameters or the generator's set-up fail. Not real-time safe.
std::shared_ptr<const WalkingPatternGenerator> loadWalkingPatternGenerator(const std::string& robot_name,
                                                                           std::string* error);

}  // namespace replan
