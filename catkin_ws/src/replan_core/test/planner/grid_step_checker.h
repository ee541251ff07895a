/// @file
/// A small StepChecker for tests: a regular action grid, axis-aligned boxes on the floor (blocks: no sole may touch
/// them; bars: a step over one needs a high enough apex), floor zones and a rectangular floor.
#pragma once

#include <cmath>
#include <vector>

#include "replan_core/action_set/action_set.h"
#include "replan_core/planner/cost_to_go.h"
#include "replan_core/planner/step_checker.h"

namespace replan {
namespace testing {

struct FloorBox {
  Eigen::AlignedBox2d box;
  double height = 1.0;  ///< m; a swing apex must clear height + 0.05 to pass over
  bool zone = false;    ///< a floor zone (never steppable, no height)
};

class GridStepChecker : public StepChecker {
 public:
  explicit GridStepChecker(const Eigen::AlignedBox2d& floor = Eigen::AlignedBox2d(Eigen::Vector2d(-5, -5),
                                                                                  Eigen::Vector2d(5, 5)),
                           double max_dx = 0.25, double max_dth = 0.30)
      : floor_(floor) {
    for (double dx = -0.10; dx <= max_dx + 1e-6; dx += 0.05)
      for (double dy = 0.17; dy <= 0.3101; dy += 0.02)
        for (double dth = -max_dth; dth <= max_dth + 1e-6; dth += 0.10)
          for (double apex : {0.05, 0.25}) {
            // hrp2c's soles (0.24 x 0.14 m) keep 2 cm apart, as the environment's action set requires.
            if (!solesClear(Pose2D(dx, dy, dth), 0.24, 0.14, 0.02)) continue;
            actions_.push_back({dx, dy, std::abs(dth) < 1e-9 ? 0.0 : dth, apex});
          }
  }

  std::vector<FloorBox> boxes;
  /// m: a support sole this close to a block cannot lift its other foot (the arms' sweep of the real volumes);
  /// every step from there then fails, as with the up half-volume. 0: no such rule.
  double liftoff_clearance = 0.0;
  mutable long checks = 0;
  mutable long liftoff_checks = 0;

  StepValidity checkLiftOff(const Footstep& support, int /*previous*/) const override {
    ++liftoff_checks;
    return liftOffBlocked(support) ? StepValidity{StepStatus::kCollision, 0} : StepValidity{};
  }
  bool liftOffBlocked(const Footstep& support) const {
    if (liftoff_clearance <= 0.0) return false;
    for (const FloorBox& b : boxes) {
      if (!b.zone && b.box.exteriorDistance(support.pose.position()) < liftoff_clearance) return true;
    }
    return false;
  }

  int actionCount() const override { return static_cast<int>(actions_.size()); }
  Footstep landing(const Footstep& support, int a) const override {
    const Action& act = actions_[a];
    Footstep f;
    f.side = otherSide(support.side);
    const double s = sideSign(f.side);
    f.pose = support.pose.compose(Pose2D(act.dx, s * act.dy, s * act.dth));
    f.apex_height = act.apex;
    return f;
  }
  int stanceAction(const Footstep&, const Footstep&) const override { return 0; }
  StepValidity checkStep(const Footstep& support, int /*previous*/, int a) const override {
    ++checks;
    if (liftOffBlocked(support)) return {StepStatus::kCollision, 0};
    // The support leg stands through the step (the real volumes hold it): an obstacle on its sole collides.
    if (!placement(support).valid()) return {StepStatus::kCollision, 0};
    const Footstep l = landing(support, a);
    StepValidity c = placement(l);
    if (!c.valid()) return c;
    // The swing foot travels from where the previous step left it; this checker only knows the support, so it
    // checks the segment from the support's stance partner position to the landing (good enough for tests).
    const Pose2D from = support.pose.compose(Pose2D(0.0, sideSign(l.side) * feetSeparation(), 0.0));
    for (const FloorBox& b : boxes) {
      if (b.zone) continue;
      for (int i = 0; i <= 20; ++i) {
        const double t = i / 20.0;
        const Eigen::Vector2d p = (1 - t) * from.position() + t * l.pose.position();
        if (b.box.exteriorDistance(p) < 0.12 && l.apex_height < b.height + 0.05) return {StepStatus::kCollision, 0};
      }
    }
    return {};
  }
  StepValidity checkStance(const Footstep& left, const Footstep& right) const override {
    StepValidity c = placement(left);
    return c.valid() ? placement(right) : c;
  }
  Eigen::AlignedBox2d floorBounds() const override { return floor_; }
  /// Each cell holds the highest box it overlaps (zones: the zone flag).
  bool fieldRaster(FieldRaster* raster) const override {
    for (int iy = 0; iy < raster->ny; ++iy) {
      for (int ix = 0; ix < raster->nx; ++ix) {
        const Eigen::Vector2d c = raster->centre(ix, iy), h(0.5 * raster->cell, 0.5 * raster->cell);
        const Eigen::AlignedBox2d cell(c - h, c + h);
        const size_t i = static_cast<size_t>(raster->index(ix, iy));
        raster->top[i] = 0.0f;
        raster->zone[i] = 0;
        for (const FloorBox& b : boxes) {
          if (!b.box.intersects(cell)) continue;
          if (b.zone) {
            raster->zone[i] = 1;
          } else {
            raster->top[i] = std::max(raster->top[i], static_cast<float>(b.height));
          }
        }
      }
    }
    return true;
  }
  double feetSeparation() const override { return 0.19; }

  StepValidity placement(const Footstep& f) const {
    if (!f.pose.isFinite()) return {StepStatus::kNonFinite, -1};
    for (int i = -2; i <= 2; ++i) {
      for (int j = -1; j <= 1; ++j) {
        const Pose2D p = f.pose.compose(Pose2D(0.06 * i, 0.07 * j, 0.0));
        if (!floor_.contains(p.position())) return {StepStatus::kOffFloor, -1};
        for (const FloorBox& b : boxes) {
          if (b.box.contains(p.position())) return {b.zone ? StepStatus::kFloorZone : StepStatus::kCollision, -1};
        }
      }
    }
    return {};
  }

 private:
  struct Action {
    double dx, dy, dth, apex;
  };
  Eigen::AlignedBox2d floor_;
  std::vector<Action> actions_;
};

inline FloorBox block(double x0, double y0, double x1, double y1, double height = 1.0) {
  return FloorBox{Eigen::AlignedBox2d(Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y1)), height, false};
}

}  // namespace testing
}  // namespace replan
