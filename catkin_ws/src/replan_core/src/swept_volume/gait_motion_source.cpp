#include "replan_core/swept_volume/swept_volume_builder.h"

namespace replan {

MotionSource motionSourceFor(std::shared_ptr<const WalkingPatternGenerator> generator) {
  MotionSource m;
  m.standing = [generator](const Pose2D& centre) { return generator->standingState(centre); };
  m.generate = [generator](const WalkState& initial, const std::vector<Footstep>& steps, LowerBodyTrajectory* out,
                           std::string* error) { return generator->generate(initial, steps, 0, out, error); };
  m.double_support = generator->parameters().double_support;
  return m;
}

}  // namespace replan
