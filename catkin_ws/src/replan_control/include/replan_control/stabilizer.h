/// @file
/// The hook for an optional stabilizer (e.g. ZMP / ankle-torque feedback): it corrects the command of a
/// cycle from the reference sample and the robot's measured state, inside the 200 Hz loop.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "replan_control/control_sample.h"

namespace replan {
namespace control {

/// Where the stabilizer finds things in the command; given once before the loop runs.
struct CommandLayout {
  double dt = 0.005;                        ///< s, loop period
  std::vector<std::string> joint_names;     ///< JointCommandData::position order (every actuated joint)
  std::array<int, kLegJoints> leg_index{};  ///< command index of each φ_lower leg joint
};

class Stabilizer {
 public:
  virtual ~Stabilizer() = default;
  virtual const char* name() const = 0;
  /// Called once, before the loop starts (not real-time). Returns false with a reason to refuse the layout.
  virtual bool configure(const CommandLayout& layout, std::string* error) = 0;
  /// Corrects `command` (already holding the reference q, velocities and base/CoM/ZMP references).
  /// `measured` is the newest measured state, nullptr when none has arrived yet. Real-time safe: no
  /// allocation, no blocking lock, no logging.
  virtual void correct(const ControlSample& reference, const MeasuredStateData* measured,
                       JointCommandData* command) = 0;
};

/// The default: the command is the reference.
class NoStabilizer : public Stabilizer {
 public:
  const char* name() const override { return "none"; }
  bool configure(const CommandLayout&, std::string*) override { return true; }
  void correct(const ControlSample&, const MeasuredStateData*, JointCommandData*) override {}
};

}  // namespace control
}  // namespace replan
