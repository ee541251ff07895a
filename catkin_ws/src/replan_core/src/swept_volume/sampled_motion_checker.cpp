#include "replan_core/swept_volume/sampled_motion_checker.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>

#include <cmath>

namespace replan {

void stepSpan(const LowerBodyTrajectory& traj, size_t step, double double_support, double* t_begin, double* t_end) {
  const StepTiming& s = traj.timing[step];
  *t_begin = static_cast<double>(s.swing_begin - traj.start_index) * traj.dt;
  if (step + 1 < traj.timing.size()) {
    *t_end = static_cast<double>(traj.timing[step + 1].swing_begin - traj.start_index) * traj.dt;
  } else {
    *t_end = static_cast<double>(s.swing_end - traj.start_index) * traj.dt + double_support;
  }
}

SampledMotionChecker::SampledMotionChecker(std::shared_ptr<const RobotBodies> bodies,
                                           std::shared_ptr<const fcl::OcTree<double>> tree)
    : bodies_(std::move(bodies)), tree_(std::move(tree)) {}

bool SampledMotionChecker::collides(const LowerBodyTrajectory& traj, double t0, double t1, double period,
                                    bool prefilter, double* t_hit, std::string* body_name) const {
  const auto& bodies = bodies_->bodies();
  const int n = static_cast<int>(std::floor((t1 - t0) / period + 1e-9));
  std::vector<Eigen::Isometry3d> poses;
  Eigen::VectorXd q;
  fcl::CollisionRequest<double> request;
  std::vector<bool> active(bodies.size(), true);
  // With the prefilter, the poses of the first pass are kept for the second.
  std::vector<std::vector<Eigen::Isometry3d>> stored;
  if (prefilter) {
    // World box of each body over the whole span: a free box clears the body at every instant.
    std::vector<Eigen::AlignedBox3d> span(bodies.size());
    stored.resize(static_cast<size_t>(n + 1));
    for (int k = 0; k <= n; ++k) {
      bodies_->linkPosesAt(traj, t0 + k * period, &poses, &q);
      for (size_t b = 0; b < bodies.size(); ++b)
        for (const auto& c : bodies[b].corners) span[b].extend(poses[static_cast<size_t>(bodies[b].link)] * c);
      stored[static_cast<size_t>(k)].swap(poses);
    }
    bool any = false;
    for (size_t b = 0; b < bodies.size(); ++b) {
      const fcl::Box<double> box(span[b].sizes());
      fcl::Transform3d tf = fcl::Transform3d::Identity();
      tf.translation() = span[b].center();
      fcl::CollisionResult<double> result;
      fcl::collide(&box, tf, tree_.get(), fcl::Transform3d::Identity(), request, result);
      active[b] = result.isCollision();
      any = any || active[b];
    }
    if (!any) return false;
  }
  for (int k = 0; k <= n; ++k) {
    const double t = t0 + k * period;
    if (prefilter) {
      poses.swap(stored[static_cast<size_t>(k)]);
    } else {
      bodies_->linkPosesAt(traj, t, &poses, &q);
    }
    for (size_t b = 0; b < bodies.size(); ++b) {
      if (!active[b]) continue;
      const RobotBody& body = bodies[b];
      for (size_t s = 0; s < body.shapes.size(); ++s) {
        fcl::CollisionResult<double> result;
        fcl::collide(body.shapes[s].get(), poses[static_cast<size_t>(body.link)] * body.shape_origins[s], tree_.get(),
                     fcl::Transform3d::Identity(), request, result);
        if (result.isCollision()) {
          if (t_hit) *t_hit = t;
          if (body_name) *body_name = body.name;
          return true;
        }
      }
    }
  }
  return false;
}

}  // namespace replan
