/// @file
/// Motion estimates of tracked obstacles from their measured poses (motion capture): velocity and angular velocity,
/// and an uncertainty that grows with the prediction time.
///
/// Each obstacle keeps its measurements of the last `window` seconds and fits a straight line through them by least
/// squares, on each axis of the position and of the rotation (as a rotation vector from the window's first pose): the
/// slope is the velocity, the line's value at the last instant the filtered pose. Within the window the motion is
/// taken as constant; the window forgets the rest, so an obstacle that turns or speeds up is followed a fraction of
/// the window later. A measurement farther from the line's prediction than `gate` standard deviations is an outlier
/// (a glitch, a marker swap) and is refused; several in a row mean the obstacle really moved there (it stopped dead,
/// was carried off or re-identified): the window restarts from it. A dropout is a gap in the window; the prediction
/// bridges it. An obstacle whose speed is below still_speed (or within its noise) is reported still, with zero
/// velocities, so that the planner checks it as a static obstacle.
///
/// An obstacle whose velocity reversed within the last `envelope_memory` seconds (a swinging bar, a door, a cart
/// going to and fro) is not predicted along its velocity, which it does not keep: it is reported oscillating, never
/// still, and checked anywhere in the range its poses took over that memory (ObstacleMotion::envelope_*), however
/// slowly it moves at the moment (at a swing's end it stands still for an instant).
///
/// Frames: poses and velocities in the frame of the measurements (the map); times in seconds on one monotonic clock.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "replan_core/common/parameter_table.h"
#include "replan_core/environment/obstacle_shape.h"
#include "replan_core/environment/world_update.h"

namespace replan {

struct ObstacleMotionParameters {
  double window = 0.3;              ///< s of measurements the velocity is fitted over
  double position_noise = 0.003;    ///< m, standard deviation of a measured position per axis (at least)
  double orientation_noise = 0.01;  ///< rad, the same for a measured rotation
  double gate = 6.0;   ///< standard deviations: a measurement beyond this from the prediction is an outlier
  int jump_after = 3;  ///< outliers in a row after which the obstacle is taken to have jumped (restart)
  /// m/s², the acceleration a prediction allows for beyond the estimate's own uncertainty: the obstacle may brake,
  /// speed up or turn. Half of it times the squared prediction time bounds how far it strays.
  double prediction_acceleration = 0.2;
  double prediction_angular_acceleration = 0.5;  ///< rad/s², the same for the rotation
  double still_speed = 0.05;                     ///< m/s: slower counts as still
  double still_angular_speed = 0.05;             ///< rad/s
  /// Velocities within this many standard deviations of zero on every axis count as still too.
  double still_sigmas = 4.0;
  /// Measurements in the window before an obstacle can count as moving: a velocity from a few frames is too uncertain
  /// to predict with (3 sigma of it over a second covers a metre after four frames at 100 Hz); until then the obstacle
  /// is still, checked where it is.
  int min_moving_samples = 10;
  /// s without a measurement after which the motion is no longer believed (the estimate is kept as still)
  double stale_after = 0.5;
  /// s: an obstacle whose velocity reversed within this long is checked anywhere in the range of its poses over it
  /// (oscillating); 0: never, every obstacle is predicted along its velocity
  double envelope_memory = 4.0;
  bool validate(std::string* error) const;
  /// Name, range, unit and meaning of every field.
  static const ParameterTable<ObstacleMotionParameters>& parameterTable();
};

/// What one measurement did to its obstacle's estimate.
enum class MotionUpdate {
  kStarted,       ///< first measurement of this obstacle: position known, velocity not yet
  kUpdated,       ///< fused
  kOutlier,       ///< refused: beyond the gate (counted)
  kJumped,        ///< the outliers in a row were real: the filter restarted at the measurement
  kNotMonotonic,  ///< refused: not later than the last measurement of this obstacle
  kInvalidPose,   ///< refused: not finite, or not a unit quaternion
};
const char* toString(MotionUpdate u);

/// The motion estimate of one obstacle at the time of its last measurement.
struct ObstacleMotion {
  double stamp = 0.0;                                  ///< s, of the last measurement fused
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< m, filtered, at `stamp`
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          ///< m/s; zero when still
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< rad/s, map frame; zero when still
  double position_sigma = 0.0;                                 ///< m, standard deviation of `position` (per axis)
  double velocity_sigma = 0.0;                   ///< m/s, of `velocity` (per axis; the prior before two measurements)
  double rotation_sigma = 0.0;                   ///< rad
  double angular_velocity_sigma = 0.0;           ///< rad/s
  double prediction_acceleration = 0.0;          ///< m/s², from the parameters
  double prediction_angular_acceleration = 0.0;  ///< rad/s²
  bool still = true;  ///< speed and angular speed within their noise: check it as a static obstacle
  /// The angular speed is beyond its noise. An obstacle that moves without turning is predicted to keep its
  /// heading: its rotation's uncertainty does not grow with the time (the allowance for acceleration still does).
  bool turning = false;
  bool stale = false;  ///< no measurement for stale_after at the time asked (see ObstacleMotionEstimator::at())
  int samples = 0;     ///< measurements in the window
  /// Its velocity reversed within envelope_memory: predict() gives the middle of the range its positions took over
  /// that memory (velocities zero), and the range's half extents and the largest turn from the present orientation
  /// over it are where else it may be. All zero when not oscillating.
  bool oscillating = false;
  Eigen::Vector3d envelope_center = Eigen::Vector3d::Zero();  ///< m, map frame
  Eigen::Vector3d envelope_half = Eigen::Vector3d::Zero();    ///< m, map-frame axes
  double envelope_rotation = 0.0;                             ///< rad

  /// The pose predicted `t` seconds after `stamp` (t >= 0), extrapolating the velocities (an oscillating obstacle:
  /// the middle of its range, at its present orientation). Real-time safe.
  ObstaclePose predict(double t) const;
  /// m, the standard deviation of the predicted position `t` s after `stamp`, from the estimate's own uncertainty
  /// (position and velocity). Real-time safe.
  double positionSigma(double t) const;
  /// rad, the same for the rotation. Real-time safe.
  double rotationSigma(double t) const;
  /// m, how far the obstacle may stray from the prediction in `t` s by accelerating at prediction_acceleration
  /// (braking, speeding up, turning): a bound, added to the sigmas. Real-time safe.
  double positionAllowance(double t) const { return 0.5 * prediction_acceleration * t * t; }
  /// rad, the same for the rotation.
  double rotationAllowance(double t) const { return 0.5 * prediction_angular_acceleration * t * t; }
};

/// What a frame of measurements did (ObstacleMotionEstimator::update(const ObstacleFrame&, double)).
struct MotionFrameResult {
  int started = 0, updated = 0, outliers = 0, jumped = 0, refused = 0;
};

class ObstacleMotionEstimator {
 public:
  explicit ObstacleMotionEstimator(const ObstacleMotionParameters& params = ObstacleMotionParameters());

  const ObstacleMotionParameters& parameters() const { return params_; }
  /// Fuses the pose of obstacle `id` measured at `stamp` (s).
  MotionUpdate update(const std::string& id, double stamp, const ObstaclePose& pose);
  /// Fuses every entry of a frame measured at `stamp` (s). Obstacles the frame does not list keep their estimate (a
  /// dropout) until it goes stale; one seen again after that starts anew.
  MotionFrameResult update(const ObstacleFrame& frame, double stamp);
  /// The obstacle left the scene: its estimate is dropped.
  void remove(const std::string& id);
  void clear();

  /// The estimate of `id` as of time `now` (s): the one of its last measurement, marked stale and still when that
  /// is older than stale_after. False when `id` is unknown.
  bool at(const std::string& id, double now, ObstacleMotion* motion) const;
  std::vector<std::string> ids() const;

  uint64_t outliers() const { return outliers_; }
  uint64_t jumps() const { return jumps_; }
  uint64_t refused() const { return refused_; }  ///< not monotonic or invalid

 private:
  struct Sample {
    double t;
    Eigen::Vector3d position, rotation;  ///< rotation vector from the window's reference orientation
  };
  /// A pose of the recent past, for the envelope of an oscillating obstacle (one per kEnvelopeStep).
  struct PastPose {
    double t;
    Eigen::Vector3d position;
    Eigen::Quaterniond orientation;
  };
  struct Track {
    ObstacleMotion m;
    std::deque<PastPose> past;                                       ///< over envelope_memory
    Eigen::Vector3d last_moving_velocity = Eigen::Vector3d::Zero();  ///< fitted, at the last fuse found moving
    double last_reversal = -1e300;  ///< s, when the moving velocity last turned against the one before it
    Eigen::Quaterniond reference = Eigen::Quaterniond::Identity();  ///< orientation the rotations are taken from
    std::deque<Sample> window;
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero(), angular_velocity = Eigen::Vector3d::Zero();  ///< fitted
    int outliers_in_row = 0;
  };
  /// Restarts the filter at the measurement; with `keep_past` (a jump, a gap; not a new track) the past poses and
  /// the last reversal stay, for envelope_memory to forget in its own time.
  void start(Track* t, double stamp, const ObstaclePose& pose, bool keep_past) const;
  /// True when the measurement lies within the gate of the track's prediction.
  bool withinGate(const Track& t, double stamp, const ObstaclePose& pose) const;
  /// Adds the measurement, drops what left the window and fits the lines again.
  void fuse(Track* t, double stamp, const ObstaclePose& pose) const;
  /// Still or moving, and the velocities reported accordingly.
  void classify(ObstacleMotion* m, const Eigen::Vector3d& velocity, const Eigen::Vector3d& angular_velocity) const;
  /// Records the pose, notes a reversal of the moving velocity, and makes an obstacle that reversed within
  /// envelope_memory oscillating, with the envelope of its recent poses.
  void updateEnvelope(Track* t) const;

  ObstacleMotionParameters params_;
  std::map<std::string, Track> tracks_;
  uint64_t outliers_ = 0, jumps_ = 0, refused_ = 0;
};

}  // namespace replan
