#include "replan_bullet_sim/mocap_emulator.h"

#include <cmath>

namespace replan {
namespace sim {

const ParameterTable<MocapOptions>& MocapOptions::parameterTable() {
  using P = MocapOptions;
  using R = ParameterRange;
  static const ParameterTable<P> table = {
      {"rate", &P::rate_hz, R::openClosed(0.0, 1000.0), "Hz", "motion-capture frames"},
      {"latency", &P::latency_s, R::closed(0.0, 1.0), "s", "from the capture instant to the frame's publication"},
      {"position_noise", &P::position_noise_m, R::closed(0.0, 0.5), "m", "standard deviation per axis"},
      {"orientation_noise", &P::orientation_noise_rad, R::closed(0.0, 1.0), "rad",
       "standard deviation of a random rotation angle per axis"},
      {"dropout_probability", &P::dropout_probability, R::closed(0.0, 1.0), "", "per obstacle and frame"},
      {"seed", &P::seed, R::closed(0, 1 << 30), "", "of the noise and the dropouts"},
  };
  return table;
}

bool MocapOptions::validate(std::string* error) const { return validateTable(parameterTable(), *this, "mocap", error); }

MocapEmulator::MocapEmulator(const MocapOptions& options) : options_(options), rng_(options.seed) {}

void MocapEmulator::capture(double t, const std::vector<Eigen::Isometry3d>& true_poses) {
  // Keep the grid of capture instants even when a call comes late, so the rate holds on average.
  const double period = 1.0 / options_.rate_hz;
  next_capture_ = std::max(next_capture_ + period, t - period + 1e-9);
  MocapFrame frame;
  frame.capture_time = t;
  for (size_t i = 0; i < true_poses.size(); ++i) {
    if (options_.dropout_probability > 0.0 && uniform_(rng_) < options_.dropout_probability) {
      ++dropped_;
      continue;
    }
    Eigen::Isometry3d p = true_poses[i];
    if (options_.position_noise_m > 0.0) {
      p.translation() += options_.position_noise_m * Eigen::Vector3d(normal_(rng_), normal_(rng_), normal_(rng_));
    }
    if (options_.orientation_noise_rad > 0.0) {
      const Eigen::Vector3d w =
          options_.orientation_noise_rad * Eigen::Vector3d(normal_(rng_), normal_(rng_), normal_(rng_));
      if (w.norm() > 0.0) p.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * p.linear();
    }
    frame.obstacles.push_back(static_cast<int>(i));
    frame.poses.push_back(p);
  }
  queue_.push_back(std::move(frame));
  ++frames_;
}

bool MocapEmulator::deliver(double t, MocapFrame* frame) {
  if (queue_.empty() || queue_.front().capture_time + options_.latency_s > t + 1e-9) return false;
  *frame = std::move(queue_.front());
  queue_.pop_front();
  return true;
}

}  // namespace sim
}  // namespace replan
