#include "replan_core/gait/walk_timeline.h"
#include "replan_core/swept_volume/swept_volume_builder.h"

namespace replan {

MotionSource motionSourceFor(std::shared_ptr<const WalkingPatternGenerator> generator) {
  MotionSource m;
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
