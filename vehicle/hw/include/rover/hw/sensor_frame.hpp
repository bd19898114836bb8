#pragma once
// The plain sensor frame the vehicle's estimator consumes: what a plant delivers
// (rover/hw/plant.hpp), whether the simulator produces it or real drivers fill it.
// No DDS, no allocation.
#include <Eigen/Core>

#include "rover/common/status.hpp"

#include <array>
#include <cstdint>

namespace rover::hw {

/// One strap-down IMU sample, in the IMU's own frame (B for the body IMU, Pj for pod j).
struct ImuSample {
  bool valid = false;                                    ///< false during a dropout
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();  ///< angular velocity of the frame in W
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();  ///< specific force (+g up at rest)
  /// Running sums of gyro_radps * dt and accel_mps2 * dt over every sample the driver
  /// read, in this IMU's frame (as WheelEncoderSample::angle_rad is to rate_radps): the
  /// change between two frames is the angle and velocity increment between them, also
  /// across frames lost on the way (vehicle::FrameGate uses them there). A dropout
  /// (valid false) clears integrals_valid for that frame: the driver read nothing.
  bool integrals_valid = false;
  Eigen::Vector3d gyro_integral_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_integral_mps = Eigen::Vector3d::Zero();
  /// How long before the frame's stamp this IMU sampled [s]: IMUs read on their own
  /// clocks are not sampled together (0: at the stamp). The vehicle brings the three to
  /// one instant before it uses them (estimator::ImuAligner).
  double sample_age_s = 0.0;
};

/// Six wheel encoders, in the wheel order of rover/model/geometry.hpp
/// [front right, front left, central right, central left, rear right, rear left].
struct WheelEncoderSample {
  bool valid = false;
  std::array<double, 6> angle_rad{};   ///< accumulated wheel angle, quantised to the encoder count
  std::array<double, 6> rate_radps{};  ///< motor driver's speed estimate
};

/// Passive pitch/roll joint encoders of one end pod (optional hardware).
struct JointEncoderSample {
  bool valid = false;
  double alpha_rad = 0.0;
  double beta_rad = 0.0;
};

/// Everything sampled at one instant (200 Hz in the default vehicle loop).
struct SensorFrame {
  double stamp_s = 0.0;  ///< sample time on the plant's clock [s]
  double dt_s = 0.0;     ///< time since the previous frame [s] (0 for the first)
  /// False when dt_s is a stand-in (vehicle::FrameGate: the first frame of a stream, a
  /// clock step, a gap longer than the estimator integrates over): the IMU samples do
  /// not stand for the time since the previous frame, so what integrates them over time
  /// starts again from the other sensors. A plant that steps its frames itself keeps true.
  bool continuous = true;
  uint64_t seq = 0;  ///< the plant's frame counter (+1 per frame; 0: none)
  ImuSample body_imu;
  ImuSample front_imu;  ///< IMU on pod 1
  ImuSample rear_imu;   ///< IMU on pod 2
  WheelEncoderSample wheels;
  JointEncoderSample front_joints;
  JointEncoderSample rear_joints;

  /// The end pod j's samples: j = 1 (front) or 2 (rear), as model::kFrontPod / kRearPod.
  [[nodiscard]] const ImuSample& pod_imu(int j) const {
    CheckEndPod(j);
    return j == 1 ? front_imu : rear_imu;
  }
  [[nodiscard]] ImuSample& pod_imu(int j) {
    CheckEndPod(j);
    return j == 1 ? front_imu : rear_imu;
  }
  [[nodiscard]] const JointEncoderSample& pod_joints(int j) const {
    CheckEndPod(j);
    return j == 1 ? front_joints : rear_joints;
  }
  [[nodiscard]] JointEncoderSample& pod_joints(int j) {
    CheckEndPod(j);
    return j == 1 ? front_joints : rear_joints;
  }

 private:
  static void CheckEndPod(int j) {
    ROVER_CHECK(j == 1 || j == 2, "SensorFrame: end pod j must be 1 (front) or 2 (rear)");
  }
};

}  // namespace rover::hw
