/// @file
/// Motion-capture emulation: samples the obstacles' true poses at a fixed rate, adds Gaussian noise, drops markers
/// at random, and delivers each frame after a latency, stamped with its capture time (as a mocap system does).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <random>
#include <string>
#include <vector>

#include "replan_core/common/parameter_table.h"

namespace replan {
namespace sim {

struct MocapOptions {
  double rate_hz = 100.0;
  double latency_s = 0.0;
  double position_noise_m = 0.0;       ///< standard deviation per axis
  double orientation_noise_rad = 0.0;  ///< standard deviation of a random rotation angle per axis
  double dropout_probability = 0.0;    ///< per obstacle and frame
  uint32_t seed = 1;
  bool validate(std::string* error) const;
  /// Name (the simulator's ~mocap/<name>), range, unit and meaning of every field.
  static const ParameterTable<MocapOptions>& parameterTable();
};

struct MocapFrame {
  double capture_time = 0.0;             ///< s, the instant the poses are of
  std::vector<int> obstacles;            ///< indices of the obstacles seen in this frame
  std::vector<Eigen::Isometry3d> poses;  ///< parallel to `obstacles`
};

class MocapEmulator {
 public:
  explicit MocapEmulator(const MocapOptions& options = MocapOptions());
  /// True when a capture is due at time t (then call capture()).
  bool due(double t) const { return t + 1e-9 >= next_capture_; }
  /// Captures the true poses (all obstacles, by index) at time t.
  void capture(double t, const std::vector<Eigen::Isometry3d>& true_poses);
  /// Pops the oldest frame whose latency has elapsed at time t.
  bool deliver(double t, MocapFrame* frame);
  uint64_t frames() const { return frames_; }
  uint64_t dropped() const { return dropped_; }

 private:
  MocapOptions options_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  double next_capture_ = 0.0;
  std::deque<MocapFrame> queue_;
  uint64_t frames_ = 0;
  uint64_t dropped_ = 0;
};

}  // namespace sim
}  // namespace replan
