/// @file
/// The robot inside Bullet: a floating-base btMultiBody built from replan_core's RobotModel (see humanoid_builder.h),
/// and the bookkeeping between model links / actuated joints and multibody links.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "replan_core/model/robot_config.h"

namespace replan {
namespace sim {

/// Collision filter groups of the simulated world.
enum CollisionGroup : int {
  kGroundGroup = 1 << 0,
  kRobotGroup = 1 << 6,
  kObstacleGroup = 1 << 7,
  kSensorGroup = 1 << 8,  ///< ray tests of the depth camera
};

/// Where a model link lives in the multibody. Links joined by fixed joints are merged into one body, whose frame is
/// at the merged centre of mass along its principal axes (Bullet wants diagonal inertia).
struct LinkBinding {
  int body = -1;                                                   ///< multibody link index; -1 is the base
  Eigen::Isometry3d body_to_link = Eigen::Isometry3d::Identity();  ///< model link frame in the body frame
};

class SimulatedHumanoid {
 public:
  SimulatedHumanoid() = default;
  ~SimulatedHumanoid();
  SimulatedHumanoid(const SimulatedHumanoid&) = delete;
  SimulatedHumanoid& operator=(const SimulatedHumanoid&) = delete;

  const Robot& robot() const { return *robot_; }
  std::shared_ptr<const Robot> robotShared() const { return robot_; }
  btMultiBody* multibody() { return multibody_.get(); }
  const btMultiBody* multibody() const { return multibody_.get(); }
  int numJoints() const { return static_cast<int>(joint_body_.size()); }
  /// Multibody link index of actuated joint `q_index`; -1 when the joint is welded.
  int jointBody(int q_index) const { return joint_body_[q_index]; }
  /// Welded joints (HumanoidOptions::weld_upper_body) have no degree of freedom: they stay at weldedPosition().
  bool isWelded(int q_index) const { return welded_[q_index] != 0; }
  double weldedPosition(int q_index) const { return weld_q_[q_index]; }
  int numWelded() const;
  /// rad (m) and rad/s: how far a position or velocity of a welded joint may be from its weld to count as at it.
  static constexpr double kWeldTolerance = 1e-6;
  /// The first welded joint (q_index) that `q` puts off its weld, or whose velocity in `qd` (when given) is not
  /// zero, beyond kWeldTolerance; -1 when none. Real-time safe.
  int weldViolation(const Eigen::VectorXd& q, const Eigen::VectorXd* qd) const;
  double effortLimit(int q_index) const { return effort_[q_index]; }
  const LinkBinding& binding(int model_link) const { return bindings_[model_link]; }
  /// Multibody body (-1 base) → the model link that heads it (its parent joint is not fixed).
  int bodyHeadLink(int body) const { return body_head_link_[body + 1]; }
  int numBodies() const { return static_cast<int>(body_head_link_.size()); }

  /// Puts the robot at `base` (pose of the model's root link) with joint positions `q` (every actuated joint), all
  /// velocities zero. False, and nothing changed, when `q` has the wrong size or moves a welded joint off its weld.
  [[nodiscard]] bool setState(const Eigen::Isometry3d& base, const Eigen::VectorXd& q);
  /// Recomputes the cached link transforms; SimulatedWorld calls it after every step. Real-time safe.
  void updateKinematics();

  /// World pose of a model link (from the last updateKinematics()). Real-time safe.
  Eigen::Isometry3d linkPose(int model_link) const;
  /// World pose of the model's root link (base_link).
  Eigen::Isometry3d basePose() const { return linkPose(robot_->model.rootLink()); }
  /// Linear velocity of the root link origin and angular velocity, world frame.
  Eigen::Vector3d baseLinearVelocity() const;
  Eigen::Vector3d baseAngularVelocity() const;
  /// Actuated joint positions / velocities in q_index order (welded joints: their weld, zero velocity). Real-time
  /// safe when the output is sized.
  void jointPositions(Eigen::VectorXd* q) const;
  void jointVelocities(Eigen::VectorXd* qd) const;
  /// Whole-body centre of mass, world frame.
  Eigen::Vector3d centerOfMass() const;

  /// The model link heading the body of a collision object, or -1 if it is not part of the robot.
  int colliderLink(const btCollisionObject* object) const;
  /// The model link a contact on child shape `child` of the object's compound is reported on: the nearest link at or
  /// above the shape's link whose URDF parent joint is not fixed (welded links keep their own). -1 if not the robot.
  int colliderLink(const btCollisionObject* object, int child) const;

 private:
  friend class HumanoidBuilder;
  std::shared_ptr<const Robot> robot_;
  btMultiBodyDynamicsWorld* world_ = nullptr;
  std::unique_ptr<btMultiBody> multibody_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits_;
  std::vector<LinkBinding> bindings_;         ///< by model link
  std::vector<int> joint_body_;               ///< by q_index
  std::vector<double> effort_;                ///< by q_index
  std::vector<char> welded_;                  ///< by q_index
  Eigen::VectorXd weld_q_;                    ///< by q_index: the weld of a welded joint, 0 otherwise
  std::vector<std::vector<int>> shape_link_;  ///< by body + 1, by compound child: the link contacts name
  std::vector<int> body_head_link_;           ///< by body + 1
  std::vector<double> body_mass_;             ///< by body + 1
  std::vector<Eigen::Isometry3d> body_pose_;  ///< by body + 1, world, cached
  btAlignedObjectArray<btQuaternion> scratch_q_;
  btAlignedObjectArray<btVector3> scratch_v_;
};

}  // namespace sim
}  // namespace replan
