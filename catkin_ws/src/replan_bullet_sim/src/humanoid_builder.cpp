#include "replan_bullet_sim/humanoid_builder.h"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>

#include <Eigen/Eigenvalues>

#include "replan_bullet_sim/bullet_conversions.h"
#include "replan_bullet_sim/mesh_shape.h"
#include "replan_core/common/logger.h"

namespace replan {
namespace sim {

const ParameterTable<HumanoidOptions>& HumanoidOptions::parameterTable() {
  using P = HumanoidOptions;
  using R = ParameterRange;
  static const ParameterTable<P> table = {
      {"friction", &P::friction, R::closed(0.0, 10.0), "", "Coulomb coefficient of every robot link"},
      {"collision_margin", &P::collision_margin, R::closed(0.0, 0.05), "m",
       "of the links' collision shapes (Bullet's default 0.04 would lift the feet visibly)"},
      {"self_collision", &P::self_collision, R(), "", "link-vs-link collisions (parent/child pairs never collide)"},
  };
  return table;
}
namespace {

// A rigid body of the multibody: model links welded together by fixed joints.
struct Body {
  int head = -1;  // model link whose parent joint is movable (or the root)
  std::vector<int> members;
  double mass = 0.0;
  Eigen::Vector3d inertia_diag = Eigen::Vector3d::Zero();
  Eigen::Isometry3d head_to_body = Eigen::Isometry3d::Identity();  // body frame in the head link frame
};

// Mass, centre of mass and principal inertia of a body; `rel[m]` is member m's frame in the head frame.
void computeInertia(const RobotModel& model, const std::vector<Eigen::Isometry3d>& rel, Body* body) {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (int m : body->members) {
    const Link& l = model.links()[m];
    mass += l.mass;
    com += l.mass * (rel[m] * l.com);
  }
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  if (mass > 1e-9) {
    com /= mass;
    for (int m : body->members) {
      const Link& l = model.links()[m];
      const Eigen::Matrix3d r = rel[m].linear();
      const Eigen::Vector3d d = rel[m] * l.com - com;
      inertia +=
          r * l.inertia * r.transpose() + l.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
  } else {
    // A massless leaf (e.g. a frame on a revolute joint) still needs a positive mass in Featherstone's algorithm.
    mass = 1e-3;
    inertia = 1e-7 * Eigen::Matrix3d::Identity();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
  body->mass = mass;
  body->inertia_diag = eig.eigenvalues().cwiseMax(1e-7);
  body->head_to_body = Eigen::Isometry3d::Identity();
  body->head_to_body.linear() = axes;
  body->head_to_body.translation() = com;
}

}  // namespace

const char* toString(BuildStatus s) {
  switch (s) {
    case BuildStatus::kOk:
      return "ok";
    case BuildStatus::kBadMesh:
      return "bad mesh";
    case BuildStatus::kInvalidModel:
      return "invalid model";
  }
  return "?";
}

BuildStatus HumanoidBuilder::build(std::shared_ptr<const Robot> robot, const HumanoidOptions& options,
                                   btMultiBodyDynamicsWorld* world, SimulatedHumanoid* out, std::string* error) {
  const Logger log("replan.sim.builder");
  const RobotModel& model = robot->model;
  const int num_links = static_cast<int>(model.links().size());
  std::vector<Eigen::Isometry3d> zero_poses;
  model.forwardKinematics(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(model.numActuated()), &zero_poses);

  // Group links into bodies. Links are in topological order, so a parent's body exists before its children.
  std::vector<int> body_of(num_links, -1);  // body index + 1 (0 = base)
  std::vector<Body> bodies;
  for (int i = 0; i < num_links; ++i) {
    const int pj = model.links()[i].parent_joint;
    if (pj >= 0 && model.joints()[pj].type == Joint::Type::kFixed) {
      body_of[i] = body_of[model.joints()[pj].parent_link];
      bodies[body_of[i]].members.push_back(i);
    } else {
      body_of[i] = static_cast<int>(bodies.size());
      Body b;
      b.head = i;
      b.members.push_back(i);
      bodies.push_back(b);
    }
  }
  std::vector<Eigen::Isometry3d> rel(num_links);  // member frame in its head's frame (fixed joints only)
  for (int i = 0; i < num_links; ++i) rel[i] = zero_poses[bodies[body_of[i]].head].inverse() * zero_poses[i];
  for (Body& b : bodies) computeInertia(model, rel, &b);

  out->robot_ = robot;
  out->world_ = world;
  out->bindings_.assign(num_links, LinkBinding());
  for (int i = 0; i < num_links; ++i) {
    out->bindings_[i].body = body_of[i] - 1;
    out->bindings_[i].body_to_link = bodies[body_of[i]].head_to_body.inverse() * rel[i];
  }
  const int n_mb_links = static_cast<int>(bodies.size()) - 1;
  auto mb = std::make_unique<btMultiBody>(n_mb_links, bodies[0].mass, toBt(bodies[0].inertia_diag), false, false);
  out->joint_body_.assign(model.numActuated(), -1);
  out->effort_.assign(model.numActuated(), 0.0);
  out->body_head_link_.clear();
  out->body_mass_.clear();
  for (const Body& b : bodies) {
    out->body_head_link_.push_back(b.head);
    out->body_mass_.push_back(b.mass);
  }

  for (int bi = 1; bi < static_cast<int>(bodies.size()); ++bi) {
    const Body& b = bodies[bi];
    const Joint& j = model.joints()[model.links()[b.head].parent_joint];
    const int parent_body = body_of[j.parent_link];
    // Joint frame in the parent body frame; the child head link frame equals the joint frame at q = 0.
    const Eigen::Isometry3d parent_to_joint = out->bindings_[j.parent_link].body_to_link * j.origin;
    const Eigen::Isometry3d& joint_to_body = b.head_to_body;
    const Eigen::Matrix3d r_parent_child = parent_to_joint.linear() * joint_to_body.linear();
    // Bullet: rotParentToThis maps parent-frame vectors to this frame; offsets as documented in btMultiBody.h.
    const btQuaternion rot_parent_to_this = toBt(Eigen::Quaterniond(r_parent_child.transpose()));
    const Eigen::Matrix3d r_body_joint = joint_to_body.linear().transpose();
    const btVector3 axis = toBt(Eigen::Vector3d(r_body_joint * j.axis));
    const btVector3 parent_com_to_pivot = toBt(Eigen::Vector3d(parent_to_joint.translation()));
    const btVector3 pivot_to_com = toBt(Eigen::Vector3d(r_body_joint * joint_to_body.translation()));
    const int link = bi - 1;
    const int parent_link = parent_body - 1;
    switch (j.type) {
      case Joint::Type::kRevolute:
      case Joint::Type::kContinuous:
        mb->setupRevolute(link, b.mass, toBt(b.inertia_diag), parent_link, rot_parent_to_this, axis,
                          parent_com_to_pivot, pivot_to_com, true);
        break;
      case Joint::Type::kPrismatic:
        mb->setupPrismatic(link, b.mass, toBt(b.inertia_diag), parent_link, rot_parent_to_this, axis,
                           parent_com_to_pivot, pivot_to_com, true);
        break;
      case Joint::Type::kFixed:
        if (error) *error = "internal: fixed joint '" + j.name + "' was not merged";
        return BuildStatus::kInvalidModel;
    }
    if (j.actuated()) {
      out->joint_body_[j.q_index] = link;
      out->effort_[j.q_index] = j.effort > 0.0 ? j.effort : 1e9;
      if (!(j.effort > 0.0)) log.warn("joint '%s' has no effort limit: motor torque unlimited", j.name.c_str());
    }
  }
  mb->finalizeMultiDof();
  // Bullet defaults to 0.04 damping on every multibody, which would hide the controller's errors.
  mb->setLinearDamping(0.0);
  mb->setAngularDamping(0.0);
  mb->setUseGyroTerm(true);
  mb->setCanSleep(false);
  mb->setHasSelfCollision(options.self_collision);
  mb->setMaxCoordinateVelocity(50.0);
  world->addMultiBody(mb.get());

  // Collision shapes, one compound per body.
  const std::string urdf_dir = robot->config.urdf_path.substr(0, robot->config.urdf_path.find_last_of('/'));
  const std::string mesh_dir = options.mesh_base_dir.empty() ? urdf_dir : options.mesh_base_dir;
  const int robot_mask =
      options.self_collision ? btBroadphaseProxy::AllFilter : (btBroadphaseProxy::AllFilter & ~kRobotGroup);
  for (int bi = 0; bi < static_cast<int>(bodies.size()); ++bi) {
    auto compound = std::make_unique<btCompoundShape>();
    for (int m : bodies[bi].members) {
      for (const CollisionGeometry& g : model.links()[m].collisions) {
        std::unique_ptr<btCollisionShape> shape;
        switch (g.type) {
          case CollisionGeometry::Type::kBox:
            shape = std::make_unique<btBoxShape>(toBt(Eigen::Vector3d(0.5 * g.size)));
            break;
          case CollisionGeometry::Type::kCylinder:
            shape = std::make_unique<btCylinderShapeZ>(btVector3(g.size.x(), g.size.x(), 0.5 * g.size.y()));
            break;
          case CollisionGeometry::Type::kSphere:
            shape = std::make_unique<btSphereShape>(g.size.x());
            break;
          case CollisionGeometry::Type::kMesh: {
            std::vector<Eigen::Vector3d> vertices;
            std::string path = g.mesh_path, mesh_error;
            if (!options.mesh_base_dir.empty() || path.empty())
              resolveMeshUri(g.mesh_filename, mesh_dir, packageSearchPath(), &path, &mesh_error);
            const MeshStatus ms = loadMeshVertices(path, g.mesh_scale, &vertices, &mesh_error);
            if (ms != MeshStatus::kOk) {
              if (error) *error = "link '" + model.links()[m].name + "': " + mesh_error;
              return BuildStatus::kBadMesh;
            }
            shape = makeConvexHull(vertices, options.collision_margin);
            break;
          }
        }
        shape->setMargin(options.collision_margin);
        const Eigen::Isometry3d in_body = out->bindings_[m].body_to_link * g.origin;
        compound->addChildShape(toBt(in_body), shape.get());
        out->shapes_.push_back(std::move(shape));
      }
    }
    if (compound->getNumChildShapes() == 0) continue;
    auto collider = std::make_unique<btMultiBodyLinkCollider>(mb.get(), bi - 1);
    collider->setCollisionShape(compound.get());
    collider->setFriction(options.friction);
    collider->setRestitution(0.0);
    // Static friction: without anchors the iterative solver lets a standing foot creep in yaw (~1e-4 rad/s).
    collider->setCollisionFlags(collider->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
    world->addCollisionObject(collider.get(), kRobotGroup, robot_mask);
    if (bi == 0) {
      mb->setBaseCollider(collider.get());
    } else {
      mb->getLink(bi - 1).m_collider = collider.get();
    }
    out->shapes_.push_back(std::move(compound));
    out->colliders_.push_back(std::move(collider));
  }

  // Joint limits of revolute and prismatic joints (continuous joints have none).
  for (int bi = 1; bi < static_cast<int>(bodies.size()); ++bi) {
    const Joint& j = model.joints()[model.links()[bodies[bi].head].parent_joint];
    if (j.type == Joint::Type::kContinuous || !(j.upper > j.lower)) continue;
    auto limit = std::make_unique<btMultiBodyJointLimitConstraint>(mb.get(), bi - 1, j.lower, j.upper);
    world->addMultiBodyConstraint(limit.get());
    out->limits_.push_back(std::move(limit));
  }
  out->multibody_ = std::move(mb);
  out->body_pose_.assign(bodies.size(), Eigen::Isometry3d::Identity());
  out->setState(Eigen::Isometry3d::Identity(), model.neutralConfiguration());
  log.info("built '%s': %d bodies from %d links, %d actuated joints, %zu joint limits, %.2f kg", model.name().c_str(),
           static_cast<int>(bodies.size()), num_links, model.numActuated(), out->limits_.size(), model.totalMass());
  return BuildStatus::kOk;
}

}  // namespace sim
}  // namespace replan
