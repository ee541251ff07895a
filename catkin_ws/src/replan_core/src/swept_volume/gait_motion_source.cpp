#include "replan_core/gait/walk_timeline.h"
#include "replan_core/swept_volume/swept_volume_builder.h"

namespace replan {

MotionSource motionSourceFor(std::shared_ptr<const WalkingPatternGenerator> generator) {
  MotionSource m;
  // The builder certifies an action by walking it in its corner contexts with no swing stretched: a kept action then
  // leaves the whole max_swing_slowdown to the planned walks, whose other contexts can ask a few percent more of the
  // joints. Where no swing is stretched both generators give the same motion, bit for bit.
  if (generator->parameters().max_swing_slowdown > 1.0) {
    GaitParameters strict = generator->parameters();
    strict.max_swing_slowdown = 1.0;
    generator = std::make_shared<const WalkingPatternGenerator>(generator->sharedRobot(), strict);
  }
  m.standing = [generator](const Pose2D& centre) { return generator->standingState(centre); };
  m.generate = [generator](const WalkState& initial, const std::vector<Footstep>& steps, LowerBodyTrajectory* out,
                           std::string* error) { return generator->generate(initial, steps, 0, out, error); };
  m.double_support = generator->parameters().double_support;
  TimelineDurations d;  // the rule reads only the obstacle apex
  d.obstacle_apex = generator->parameters().obstacle_apex;
  if (generator->parameters().obstacle_waist_drop > 0.0)
    m.lowers_waist = [d](const Pose2D& stance, const Pose2D& swing_start, double apex) {
      return lowersWaist(d, stance, swing_start, apex);
    };
  return m;
}

}  // namespace replan
