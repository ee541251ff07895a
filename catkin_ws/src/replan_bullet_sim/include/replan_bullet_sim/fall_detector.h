/// @file
/// A fall: the waist below a height or the trunk tilted beyond an angle. Latched: once fallen, always fallen.
#pragma once

#include <Eigen/Geometry>
#include <string>

namespace replan {
namespace sim {

struct FallOptions {
  double min_waist_height = 0.4;  ///< m above the floor
  double max_tilt = 0.6;          ///< rad between the base z axis and the vertical
  bool validate(std::string* error) const;
};

class FallDetector {
 public:
  explicit FallDetector(const FallOptions& options = FallOptions()) : options_(options) {}
  /// Returns true once the robot has fallen. Real-time safe.
  bool update(double t, const Eigen::Isometry3d& base);
  bool fallen() const { return fallen_; }
  double fallTime() const { return fall_time_; }
  /// "waist height 0.31 m < 0.40 m" or "tilt 0.82 rad > 0.60 rad"; empty while standing.
  const std::string& reason() const { return reason_; }
  static double tilt(const Eigen::Isometry3d& base);

 private:
  FallOptions options_;
  bool fallen_ = false;
  double fall_time_ = 0.0;
  std::string reason_;
};

}  // namespace sim
}  // namespace replan
