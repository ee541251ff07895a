/// @file
/// The Bullet world: ground plane with friction, the humanoid with its PD motors, static and kinematic obstacles.
/// One step() is one physics step (1 ms by default). ROS-free.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "replan_bullet_sim/humanoid_builder.h"
#include "replan_bullet_sim/pd_motors.h"
#include "replan_core/common/parameter_table.h"

namespace replan {
namespace sim {

struct WorldOptions {
  double time_step = 0.001;      ///< s
  double gravity = 9.81;         ///< m/s²
  double ground_friction = 1.0;  ///< combined with the links' friction by Bullet (product)
  int solver_iterations = 30;    ///< enough for the servos, the limits and the foot contacts at 1 kHz
  HumanoidOptions humanoid;
  ServoOptions servo;
  /// Its own table's ranges, the humanoid's and the servos'.
  bool validate(std::string* error) const;
  /// The world's own numeric options (the node reads them as ~<name>).
  static const ParameterTable<WorldOptions>& parameterTable();
};

/// A rigid obstacle as the simulator sees it. Kinematic obstacles are moved by setObstaclePose() and push the robot.
struct ObstacleBody {
  enum class Shape { kBox, kCylinder, kSphere, kMesh };
  std::string id;
  Shape shape = Shape::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box x y z; cylinder radius, height; sphere radius
  std::string mesh_path;                           ///< kMesh: resolved file path
  double scale = 1.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< centre of the shape (mesh: its origin)
  bool kinematic = false;
};

/// One contact point of the robot from the last step.
struct RobotContact {
  int link = -1;      ///< model link in contact (SimulatedHumanoid::colliderLink(object, child))
  int obstacle = -1;  ///< obstacle index, -1 for the ground
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< world, on the robot
  double depth = 0.0;                                  ///< m, positive when penetrating
  double normal_force = 0.0;                           ///< N, from the solver's impulse
};

/// Ground reaction of the two feet (soles on the floor only).
struct FootForces {
  double normal_force[2] = {0.0, 0.0};  ///< N, by Side
  Eigen::Vector3d cop[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Vector3d zmp = Eigen::Vector3d::Zero();  ///< centre of pressure of both feet (valid when total > 0)
  double total() const { return normal_force[0] + normal_force[1]; }
};

enum class WorldStatus { kOk, kBadOptions, kBadRobot, kBadObstacle };
const char* toString(WorldStatus s);

class SimulatedWorld {
 public:
  SimulatedWorld();
  ~SimulatedWorld();

  WorldStatus init(std::shared_ptr<const Robot> robot, const WorldOptions& options, std::string* error);
  /// Adds an obstacle; returns its index, or -1 with the reason.
  int addObstacle(const ObstacleBody& obstacle, std::string* error);
  int numObstacles() const { return static_cast<int>(obstacles_.size()); }
  const ObstacleBody& obstacle(int i) const { return obstacles_[i].spec; }
  /// Moves a kinematic obstacle; Bullet derives its velocity for the contacts. Real-time safe.
  void setObstaclePose(int i, const Eigen::Isometry3d& pose);
  Eigen::Isometry3d obstaclePose(int i) const;

  SimulatedHumanoid& humanoid() { return humanoid_; }
  const SimulatedHumanoid& humanoid() const { return humanoid_; }
  PdMotors& motors() { return motors_; }

  /// One physics step: motor torques, dynamics, kinematics, contacts. Real-time safe after the first steps (Bullet's
  /// pools grow to their working size and stay there).
  void step();
  double time() const { return time_; }
  int64_t steps() const { return steps_; }
  double timeStep() const { return options_.time_step; }

  /// Robot contacts (ground and obstacles) of the last step.
  const std::vector<RobotContact>& contacts() const { return contacts_; }
  const FootForces& footForces() const { return foot_forces_; }
  /// Model link index of each sole frame, by Side.
  int soleLink(Side s) const { return sole_link_[static_cast<int>(s)]; }

  btCollisionWorld* collisionWorld();
  const btCollisionWorld* collisionWorld() const;

 private:
  struct Obstacle {
    ObstacleBody spec;
    std::unique_ptr<btCollisionShape> shape;
    std::unique_ptr<btDefaultMotionState> motion;
    std::unique_ptr<btRigidBody> body;
  };
  void collectContacts();

  WorldOptions options_;
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
  std::unique_ptr<btCollisionShape> ground_shape_;
  std::unique_ptr<btCollisionObject> ground_;
  std::vector<Obstacle> obstacles_;
  SimulatedHumanoid humanoid_;
  PdMotors motors_;
  int sole_link_[2] = {-1, -1};
  int foot_body_[2] = {-2, -2};
  double time_ = 0.0;
  int64_t steps_ = 0;
  std::vector<RobotContact> contacts_;
  FootForces foot_forces_;
};

}  // namespace sim
}  // namespace replan
