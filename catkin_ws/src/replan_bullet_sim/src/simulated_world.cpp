#include "replan_bullet_sim/simulated_world.h"

#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>

#include <cmath>

#include "replan_bullet_sim/bullet_conversions.h"
#include "replan_bullet_sim/joint_row_solver.h"
#include "replan_bullet_sim/mesh_shape.h"
#include "replan_core/common/logger.h"

namespace replan {
namespace sim {
namespace {
constexpr int kGroundUserIndex = -2;
constexpr double kTouchDistance = 1e-3;  // m
}  // namespace

const char* toString(WorldStatus s) {
  switch (s) {
    case WorldStatus::kOk:
      return "ok";
    case WorldStatus::kBadOptions:
      return "bad options";
    case WorldStatus::kBadRobot:
      return "bad robot";
    case WorldStatus::kBadObstacle:
      return "bad obstacle";
  }
  return "?";
}

const ParameterTable<WorldOptions>& WorldOptions::parameterTable() {
  using P = WorldOptions;
  using R = ParameterRange;
  static const ParameterTable<P> table = {
      {"time_step", &P::time_step, R::openClosed(1e-5, 0.01), "s", "physics step"},
      {"gravity", &P::gravity, R{0.0, 100.0, false, true}, "m/s^2", "downwards"},
      {"ground_friction", &P::ground_friction, R::closed(0.0, 10.0), "",
       "Coulomb coefficient of the floor (Bullet multiplies it with the links')"},
      {"solver_iterations", &P::solver_iterations, R::closed(1, 1000), "", "of the multibody solver per step"},
  };
  return table;
}

bool WorldOptions::validate(std::string* error) const {
  return validateTable(parameterTable(), *this, "world", error) &&
         validateTable(HumanoidOptions::parameterTable(), humanoid, "humanoid", error) &&
         servo.validate(time_step, error);
}

SimulatedWorld::SimulatedWorld() = default;

SimulatedWorld::~SimulatedWorld() {
  if (!world_) return;
  for (auto& o : obstacles_) world_->removeRigidBody(o.body.get());
  if (ground_) world_->removeCollisionObject(ground_.get());
}

btCollisionWorld* SimulatedWorld::collisionWorld() { return world_.get(); }
const btCollisionWorld* SimulatedWorld::collisionWorld() const { return world_.get(); }

WorldStatus SimulatedWorld::init(std::shared_ptr<const Robot> robot, const WorldOptions& options, std::string* error) {
  if (!options.validate(error)) return WorldStatus::kBadOptions;
  options_ = options;
  config_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<JointRowSolver>();
  world_ =
      std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(), config_.get());
  world_->setGravity(btVector3(0, 0, -options.gravity));
  world_->getSolverInfo().m_numIterations = options.solver_iterations;
  // Split impulse keeps penetration recovery from adding energy to the feet.
  world_->getSolverInfo().m_splitImpulse = 1;

  ground_shape_ = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0);
  btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, ground_shape_.get());
  auto ground = std::make_unique<btRigidBody>(info);
  ground->setFriction(options.ground_friction);
  ground->setRestitution(0.0);
  ground->setUserIndex(kGroundUserIndex);
  ground->setCollisionFlags(ground->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
  world_->addRigidBody(ground.get(), kGroundGroup, kRobotGroup | kSensorGroup);
  ground_ = std::move(ground);

  const BuildStatus b = HumanoidBuilder::build(robot, options.humanoid, world_.get(), &humanoid_, error);
  if (b != BuildStatus::kOk) return WorldStatus::kBadRobot;
  for (int s = 0; s < 2; ++s) {
    sole_link_[s] = robot->legs[s].soleLink();
    foot_body_[s] = humanoid_.binding(sole_link_[s]).body;
  }
  motors_.configure(&humanoid_, world_.get(), options.time_step, options.servo);
  contacts_.reserve(512);
  time_ = 0.0;
  steps_ = 0;
  return WorldStatus::kOk;
}

int SimulatedWorld::addObstacle(const ObstacleBody& spec, std::string* error) {
  Obstacle o;
  o.spec = spec;
  const double margin = options_.humanoid.collision_margin;
  if (!spec.pose.matrix().allFinite() || !spec.size.allFinite()) {
    if (error) *error = "obstacle '" + spec.id + "': non-finite pose or size";
    return -1;
  }
  switch (spec.shape) {
    case ObstacleBody::Shape::kBox:
      if (!(spec.size.minCoeff() > 0.0)) {
        if (error) *error = "obstacle '" + spec.id + "': box size must be > 0";
        return -1;
      }
      o.shape = std::make_unique<btBoxShape>(toBt(Eigen::Vector3d(0.5 * spec.size)));
      break;
    case ObstacleBody::Shape::kCylinder:
      if (!(spec.size.x() > 0.0 && spec.size.y() > 0.0)) {
        if (error) *error = "obstacle '" + spec.id + "': cylinder radius and height must be > 0";
        return -1;
      }
      o.shape = std::make_unique<btCylinderShapeZ>(btVector3(spec.size.x(), spec.size.x(), 0.5 * spec.size.y()));
      break;
    case ObstacleBody::Shape::kSphere:
      if (!(spec.size.x() > 0.0)) {
        if (error) *error = "obstacle '" + spec.id + "': sphere radius must be > 0";
        return -1;
      }
      o.shape = std::make_unique<btSphereShape>(spec.size.x());
      break;
    case ObstacleBody::Shape::kMesh: {
      std::vector<Eigen::Vector3d> vertices;
      std::string mesh_error;
      if (loadMeshVertices(spec.mesh_path, Eigen::Vector3d::Constant(spec.scale), &vertices, &mesh_error) !=
          MeshStatus::kOk) {
        if (error) *error = "obstacle '" + spec.id + "': " + mesh_error;
        return -1;
      }
      o.shape = makeConvexHull(vertices, margin);
      break;
    }
  }
  o.shape->setMargin(margin);
  o.motion = std::make_unique<btDefaultMotionState>(toBt(spec.pose));
  btRigidBody::btRigidBodyConstructionInfo info(0.0, o.motion.get(), o.shape.get());
  o.body = std::make_unique<btRigidBody>(info);
  o.body->setFriction(options_.ground_friction);
  o.body->setRestitution(0.0);
  if (spec.kinematic) {
    o.body->setCollisionFlags(o.body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    o.body->setActivationState(DISABLE_DEACTIVATION);
  }
  const int index = static_cast<int>(obstacles_.size());
  o.body->setUserIndex(index);
  world_->addRigidBody(o.body.get(), kObstacleGroup, kRobotGroup | kSensorGroup);
  obstacles_.push_back(std::move(o));
  return index;
}

void SimulatedWorld::setObstaclePose(int i, const Eigen::Isometry3d& pose) {
  Obstacle& o = obstacles_[i];
  const btTransform t = toBt(pose);
  o.motion->setWorldTransform(t);
  if (!o.spec.kinematic) o.body->setWorldTransform(t);
}

Eigen::Isometry3d SimulatedWorld::obstaclePose(int i) const {
  btTransform t;
  obstacles_[i].motion->getWorldTransform(t);
  return toEigen(t);
}

void SimulatedWorld::step() {
  motors_.apply();
  world_->stepSimulation(options_.time_step, 0, options_.time_step);
  motors_.readTorques();
  humanoid_.updateKinematics();
  time_ += options_.time_step;
  ++steps_;
  collectContacts();
}

void SimulatedWorld::collectContacts() {
  contacts_.clear();
  foot_forces_ = FootForces();
  Eigen::Vector3d moment[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  const int n = dispatcher_->getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* manifold = dispatcher_->getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    const bool robot_is_a = humanoid_.colliderLink(a) >= 0;
    const btCollisionObject* robot = robot_is_a ? a : b;
    const btCollisionObject* other = robot_is_a ? b : a;
    if (humanoid_.colliderLink(robot) < 0) continue;
    if (humanoid_.colliderLink(other) >= 0) continue;  // self-collision: not an obstacle contact
    const int other_index = other->getUserIndex();
    const int obstacle = other_index == kGroundUserIndex ? -1 : other_index;
    const int body = humanoid_.binding(humanoid_.colliderLink(robot)).body;
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& pt = manifold->getContactPoint(p);
      // Bullet keeps points up to its breaking threshold; a point bears load when the solver applied an impulse,
      // and it touches when it is within the collision margins.
      if (pt.getDistance() > kTouchDistance && pt.m_appliedImpulse <= 0.0) continue;
      // The compound's child that touched names the link (a body holds several links when joints are welded).
      const int link = humanoid_.colliderLink(robot, robot_is_a ? pt.m_index0 : pt.m_index1);
      RobotContact c;
      c.link = link;
      c.obstacle = obstacle;
      c.position = toEigen(robot_is_a ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
      c.depth = std::max(0.0, -static_cast<double>(pt.getDistance()));
      c.normal_force = std::max(0.0, static_cast<double>(pt.m_appliedImpulse) / options_.time_step);
      if (contacts_.size() < contacts_.capacity()) contacts_.push_back(c);
      if (obstacle != -1) continue;
      for (int s = 0; s < 2; ++s) {
        if (body != foot_body_[s]) continue;
        foot_forces_.normal_force[s] += c.normal_force;
        moment[s] += c.normal_force * c.position;
      }
    }
  }
  Eigen::Vector3d total_moment = Eigen::Vector3d::Zero();
  for (int s = 0; s < 2; ++s) {
    if (foot_forces_.normal_force[s] > 1e-6) foot_forces_.cop[s] = moment[s] / foot_forces_.normal_force[s];
    total_moment += moment[s];
  }
  if (foot_forces_.total() > 1e-6) foot_forces_.zmp = total_moment / foot_forces_.total();
}

}  // namespace sim
}  // namespace replan
