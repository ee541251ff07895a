#include "replan_core/gait/footstep_pattern.h"

namespace replan {

std::vector<Footstep> regularWalk(const Pose2D& start, double feet_separation, const RegularWalk& walk) {
  std::vector<Footstep> steps;
  Side side;
  switch (walk.first) {
    case RegularWalk::First::kLeft:
      side = Side::kLeft;
      break;
    case RegularWalk::First::kRight:
      side = Side::kRight;
      break;
    default:
      side = (walk.lateral < 0.0 || (walk.lateral == 0.0 && walk.turn < 0.0)) ? Side::kRight : Side::kLeft;
  }
  Pose2D frame = start;
  for (int i = 0; i < walk.steps; ++i) {
    if (i + 1 < walk.steps) {
      const double lateral = sideSign(side) * walk.lateral > 0.0 ? walk.lateral : 0.0;
      frame = frame.compose(Pose2D(walk.stride, lateral, walk.turn));
    }
    steps.push_back({side, frame.compose(Pose2D(0.0, sideSign(side) * 0.5 * feet_separation, 0.0)), walk.apex_height});
    side = otherSide(side);
  }
  return steps;
}

}  // namespace replan
