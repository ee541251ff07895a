#include "replan_bullet_sim/simulated_humanoid.h"

#include <cmath>

#include "replan_bullet_sim/bullet_conversions.h"

namespace replan {
namespace sim {

SimulatedHumanoid::~SimulatedHumanoid() {
  if (!world_) return;
  for (auto& l : limits_) world_->removeMultiBodyConstraint(l.get());
  for (auto& c : colliders_) world_->removeCollisionObject(c.get());
  if (multibody_) world_->removeMultiBody(multibody_.get());
}

int SimulatedHumanoid::numWelded() const {
  int n = 0;
  for (char w : welded_) n += w ? 1 : 0;
  return n;
}

int SimulatedHumanoid::weldViolation(const Eigen::VectorXd& q, const Eigen::VectorXd* qd) const {
  for (int i = 0; i < numJoints() && i < q.size(); ++i) {
    if (!welded_[i]) continue;
    if (!(std::abs(q[i] - weld_q_[i]) <= kWeldTolerance)) return i;
    if (qd && i < qd->size() && !(std::abs((*qd)[i]) <= kWeldTolerance)) return i;
  }
  return -1;
}

bool SimulatedHumanoid::setState(const Eigen::Isometry3d& base, const Eigen::VectorXd& q) {
  if (q.size() != numJoints() || weldViolation(q, nullptr) >= 0) return false;
  const int root = robot_->model.rootLink();
  // The multibody base frame is the root body's frame: root link pose composed with the link's place in its body.
  multibody_->setBaseWorldTransform(toBt(base * bindings_[root].body_to_link.inverse()));
  multibody_->setBaseVel(btVector3(0, 0, 0));
  multibody_->setBaseOmega(btVector3(0, 0, 0));
  for (int i = 0; i < numJoints(); ++i) {
    if (joint_body_[i] < 0) continue;
    multibody_->setJointPos(joint_body_[i], q[i]);
    multibody_->setJointVel(joint_body_[i], 0.0);
  }
  updateKinematics();
  return true;
}

void SimulatedHumanoid::updateKinematics() {
  scratch_q_.resize(multibody_->getNumLinks() + 1);
  scratch_v_.resize(multibody_->getNumLinks() + 1);
  multibody_->forwardKinematics(scratch_q_, scratch_v_);
  multibody_->updateCollisionObjectWorldTransforms(scratch_q_, scratch_v_);
  body_pose_[0] = toEigen(multibody_->getBaseWorldTransform());
  for (int i = 0; i < multibody_->getNumLinks(); ++i) {
    body_pose_[i + 1] = toEigen(multibody_->getLink(i).m_cachedWorldTransform);
  }
}

Eigen::Isometry3d SimulatedHumanoid::linkPose(int model_link) const {
  const LinkBinding& b = bindings_[model_link];
  return body_pose_[b.body + 1] * b.body_to_link;
}

Eigen::Vector3d SimulatedHumanoid::baseAngularVelocity() const { return toEigen(multibody_->getBaseOmega()); }

Eigen::Vector3d SimulatedHumanoid::baseLinearVelocity() const {
  const Eigen::Vector3d v_com = toEigen(multibody_->getBaseVel());
  const Eigen::Vector3d offset = basePose().translation() - body_pose_[0].translation();
  return v_com + baseAngularVelocity().cross(offset);
}

void SimulatedHumanoid::jointPositions(Eigen::VectorXd* q) const {
  if (q->size() != numJoints()) q->resize(numJoints());
  for (int i = 0; i < numJoints(); ++i) (*q)[i] = welded_[i] ? weld_q_[i] : multibody_->getJointPos(joint_body_[i]);
}

void SimulatedHumanoid::jointVelocities(Eigen::VectorXd* qd) const {
  if (qd->size() != numJoints()) qd->resize(numJoints());
  for (int i = 0; i < numJoints(); ++i) (*qd)[i] = welded_[i] ? 0.0 : multibody_->getJointVel(joint_body_[i]);
}

Eigen::Vector3d SimulatedHumanoid::centerOfMass() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (size_t b = 0; b < body_pose_.size(); ++b) {
    sum += body_mass_[b] * body_pose_[b].translation();
    mass += body_mass_[b];
  }
  return sum / mass;
}

int SimulatedHumanoid::colliderLink(const btCollisionObject* object) const {
  const btMultiBodyLinkCollider* collider = btMultiBodyLinkCollider::upcast(object);
  if (!collider || collider->m_multiBody != multibody_.get()) return -1;
  return body_head_link_[collider->m_link + 1];
}

int SimulatedHumanoid::colliderLink(const btCollisionObject* object, int child) const {
  const btMultiBodyLinkCollider* collider = btMultiBodyLinkCollider::upcast(object);
  if (!collider || collider->m_multiBody != multibody_.get()) return -1;
  const std::vector<int>& links = shape_link_[collider->m_link + 1];
  // Bullet names the compound's child of a contact point (m_index0/1); anything else falls back to the body.
  return child >= 0 && child < static_cast<int>(links.size()) ? links[child] : body_head_link_[collider->m_link + 1];
}

}  // namespace sim
}  // namespace replan
