/// @file
/// Regular footstep sequences (straight, sideways, turning, backwards walks) for tools, tests and benchmarks.
#pragma once

#include <vector>

#include "replan_core/common/pose2d.h"

namespace replan {

/// A regular walk. A walking frame starts at the feet centre; before each step it advances by (stride, lateral,
/// turn) in its own frame, and the foot lands at the frame ± feet_separation / 2. The lateral advance only comes
/// on the steps of the foot on that side (the leading foot steps out, the other one closes up), so the feet never
/// cross. The last step lands beside the other foot without advancing: the walk ends with the feet together.
struct RegularWalk {
  int steps = 6;             ///< number of footsteps, the closing one included (>= 1)
  double stride = 0.2;       ///< m per step, forward (negative: backwards)
  double lateral = 0.0;      ///< m per two steps, to the left (negative: right)
  double turn = 0.0;         ///< rad per step, counter-clockwise
  double apex_height = 0.0;  ///< m; 0 = the generator's default
  /// The foot that moves first; by default the one on the side of the lateral motion or turn (left if none).
  enum class First { kAuto, kLeft, kRight } first = First::kAuto;
};

/// The footsteps of `walk` from the feet centre `start` (sole centres on the floor).
std::vector<Footstep> regularWalk(const Pose2D& start, double feet_separation, const RegularWalk& walk);

}  // namespace replan
