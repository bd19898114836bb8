#pragma once
// The wheels' vibration taken out of the IMU samples before the estimator sees them
// (docs/SENSORS.md "Vibration"). Tread lugs and gear mesh shake each pod at a fixed
// number of cycles per wheel revolution, with an amplitude that grows with the wheel
// rate, which the joint filters would read as tilt. Since the wheel encoders give the vibration's
// phase, it can be subtracted without any lag: per IMU and axis, an adaptive canceller
// learns the amplitude and phase of one sinusoid at `cycles_per_rev` times its pod's mean
// wheel angle (the body IMU sits on the central pod). Anything not synchronous with the
// wheels (motion, impacts, broadband vibration) passes as it is. Pure (no DDS, no clock:
// time is the frames' dt), allocation-free.
#include <Eigen/Core>

#include <array>

#include "rover/hw/sensor_frame.hpp"

namespace rover::estimator {

struct VibrationCancellerOptions {
  /// Vibration cycles per wheel revolution (the tread's lug count); 0 turns it off.
  double cycles_per_rev = 48.0;
  /// Below this pod wheel rate nothing is learned: the vibration is small there and its
  /// frequency approaches the mechanism's own motion [rad/s].
  double learn_min_wheel_rate_radps = 0.3;
  /// How fast the amplitude and phase follow a change, once learned (the notch's
  /// width): slow, since over a riser the mechanism's own motion correlates with the
  /// wheels' phase for a while [s].
  double learn_time_constant_s = 4.0;
  /// A residual beyond these (an impact, a riser) teaches nothing [m/s^2], [rad/s].
  double learn_max_accel_mps2 = 1.0;
  double learn_max_gyro_radps = 0.1;
};

class VibrationCanceller {
 public:
  explicit VibrationCanceller(VibrationCancellerOptions options = {}) : options_(options) {}

  /// Subtracts the learned vibration from each valid IMU sample of `frame` (in whatever
  /// axes they are: one canceller per axis), then learns from the residual. Frames
  /// without valid wheel encoders pass untouched.
  void Cancel(hw::SensorFrame* frame);

  /// The learned vibration amplitude of IMU k (0 body, 1 front, 2 rear) per rad/s of
  /// its pod's wheel rate, per axis [m/s^2 per rad/s], [rad/s per rad/s].
  [[nodiscard]] Eigen::Vector3d AccelAmplitude(std::size_t k) const;
  [[nodiscard]] Eigen::Vector3d GyroAmplitude(std::size_t k) const;

 private:
  /// One sinusoid per axis: y = (w_sin sin(phase) + w_cos cos(phase)) |wheel rate|, on
  /// top of a running mean of the cleaned signal.
  struct Channel {
    bool mean_valid = false;
    double learned_s = 0.0;  ///< time spent learning
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    Eigen::Vector3d w_sin = Eigen::Vector3d::Zero();
    Eigen::Vector3d w_cos = Eigen::Vector3d::Zero();
  };
  void Filter(Channel* channel, double s, double c, double rate_radps, double dt_s, double max_residual,
              Eigen::Vector3d* sample) const;

  VibrationCancellerOptions options_;
  std::array<Channel, 3> accel_{};
  std::array<Channel, 3> gyro_{};
};

}  // namespace rover::estimator
