#include "rover/estimator/imu_calibration.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "estimator_internal.hpp"
#include "rover/model/screws.hpp"

namespace rover::estimator {
namespace {

constexpr double kRestMeanTimeConstantS = 0.5;  ///< the accelerometers' running mean, once ready

std::array<const hw::ImuSample*, 3> Imus(const hw::SensorFrame& frame) {
  return {&frame.body_imu, &frame.front_imu, &frame.rear_imu};
}

}  // namespace

Eigen::Matrix3d ImuCalibration::R_FI(std::size_t k) const {
  const Eigen::Matrix3d R_mounting = mounting[k].R_FI();
  if (yaw_alignment_rad[k] == 0.0) return R_mounting;
  return Eigen::AngleAxisd(yaw_alignment_rad[k], Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_mounting;
}

void CorrectFrame(const ImuCalibration& calibration, hw::SensorFrame* frame) {
  hw::ImuSample* imus[3] = {&frame->body_imu, &frame->front_imu, &frame->rear_imu};
  for (std::size_t k = 0; k < 3; ++k) {
    hw::ImuSample& s = *imus[k];
    if (!s.valid) continue;
    const hw::ImuMounting& m = calibration.mounting[k];
    const Eigen::Matrix3d R_FI = calibration.R_FI(k);
    const Eigen::Vector3d w_F = R_FI * (s.gyro_radps - calibration.gyro_bias_I_radps[k]);
    const Eigen::Vector3d f_F = R_FI * (s.accel_mps2 - calibration.accel_bias_I_mps2[k]);
    s.gyro_radps = w_F;
    s.accel_mps2 = f_F - w_F.cross(w_F.cross(m.p_FI_F_m));
  }
}

void ImuAligner::Align(hw::SensorFrame* frame) {
  hw::ImuSample* imus[3] = {&frame->body_imu, &frame->front_imu, &frame->rear_imu};
  const double dt = frame->dt_s;
  double oldest_s = 0.0;
  for (const hw::ImuSample* s : imus) {
    if (s->valid) oldest_s = std::max(oldest_s, std::clamp(s->sample_age_s, 0.0, std::max(0.0, dt)));
  }
  for (std::size_t k = 0; k < 3; ++k) {
    hw::ImuSample& s = *imus[k];
    Previous& prev = previous_[k];
    if (!s.valid) {
      prev.valid = false;
      continue;
    }
    const Eigen::Vector3d gyro_radps = s.gyro_radps;
    const Eigen::Vector3d accel_mps2 = s.accel_mps2;
    const double age_s = std::clamp(s.sample_age_s, 0.0, std::max(0.0, dt));
    if (prev.valid && frame->continuous && dt > 0.0 && oldest_s > age_s) {
      const double back = (oldest_s - age_s) / dt;
      s.gyro_radps += back * (prev.gyro_radps - gyro_radps);
      s.accel_mps2 += back * (prev.accel_mps2 - accel_mps2);
      s.sample_age_s = oldest_s;
    }
    prev = {true, gyro_radps, accel_mps2};
  }
}

ImuCalibrator::ImuCalibrator(ImuCalibratorOptions options) : options_(options) {
  Restart();
  for (std::size_t k = 0; k < 3; ++k) {
    gyro_rest_mean_[k].setZero();
    accel_rest_mean_[k].setZero();
  }
}

void ImuCalibrator::Restart() {
  samples_ = 0;
  rest_s_ = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    gyro_sum_[k].setZero();
    accel_sum_[k].setZero();
    gyro_mean_[k].setZero();
    accel_mean_[k].setZero();
  }
}

bool ImuCalibrator::WheelsAtRest(const hw::SensorFrame& frame) const {
  if (!frame.wheels.valid) return false;
  for (double r : frame.wheels.rate_radps) {
    if (!(std::abs(r) < options_.wheel_rest_radps)) return false;
  }
  return true;
}

bool ImuCalibrator::AtRest(const hw::SensorFrame& frame) const {
  if (!WheelsAtRest(frame)) return false;
  if (samples_ == 0) return true;  // nothing to compare the IMUs with yet
  const auto imus = Imus(frame);
  for (std::size_t k = 0; k < 3; ++k) {
    if ((imus[k]->gyro_radps - gyro_mean_[k]).norm() >= options_.gyro_rest_radps) return false;
    if ((imus[k]->accel_mps2 - accel_mean_[k]).norm() >= options_.accel_rest_mps2) return false;
  }
  return true;
}

ImuCalibrator::Phase ImuCalibrator::Add(const hw::SensorFrame& frame, ImuCalibration* calibration) {
  const auto imus = Imus(frame);
  // A frame without all three IMUs says nothing about rest: skipped (a dropout neither
  // restarts nor completes the average).
  if (!Usable(*imus[0]) || !Usable(*imus[1]) || !Usable(*imus[2])) return phase_;
  const double dt = std::max(0.0, frame.dt_s);
  const bool rest = AtRest(frame);
  if (phase_ == Phase::kCalibrating) {
    if (!rest) {
      if (samples_ > 0) ++restarts_;
      moved_ = true;
      Restart();
      return phase_;
    }
    ++samples_;
    rest_s_ += dt;
    const double n = samples_;
    for (std::size_t k = 0; k < 3; ++k) {
      gyro_sum_[k] += imus[k]->gyro_radps;
      accel_sum_[k] += imus[k]->accel_mps2;
      gyro_mean_[k] = gyro_sum_[k] / n;
      accel_mean_[k] = accel_sum_[k] / n;
    }
    if (rest_s_ >= options_.startup_s) {
      if (options_.joint_zero_max_rad > 0.0) ZeroJoints(frame, calibration);
      calibration->gyro_bias_I_radps = gyro_mean_;
      gyro_rest_mean_ = gyro_mean_;
      accel_rest_mean_ = accel_mean_;
      phase_ = Phase::kReady;
      rest_s_ = 0.0;
    }
    return phase_;
  }
  // Ready: the rest test compares the gyros with their offsets and the accelerometers
  // with a running mean; standing long enough, each offset follows its gyro slowly.
  const double a = std::min(1.0, dt / kRestMeanTimeConstantS);
  bool still = WheelsAtRest(frame);
  for (std::size_t k = 0; k < 3; ++k) {
    still = still &&
            (imus[k]->gyro_radps - calibration->gyro_bias_I_radps[k]).norm() < options_.gyro_rest_radps &&
            (imus[k]->accel_mps2 - accel_mean_[k]).norm() < options_.accel_rest_mps2;
    accel_mean_[k] += a * (imus[k]->accel_mps2 - accel_mean_[k]);
  }
  rest_s_ = still ? rest_s_ + dt : 0.0;
  if (rest_s_ > options_.refine_after_rest_s) {
    const double b = std::min(1.0, dt / options_.refine_time_constant_s);
    for (std::size_t k = 0; k < 3; ++k) {
      calibration->gyro_bias_I_radps[k] += b * (imus[k]->gyro_radps - calibration->gyro_bias_I_radps[k]);
    }
  }
  return phase_;
}

// Each end pod's mean reading, corrected as the frame will be, against the body's gravity
// direction turned into the pod by the joints' angles: the part across it is the pods'
// offset change since the file (or a rover not on one plane). Both pods or neither: one
// zeroed and one not would leave the joints' errors unlike each other.
void ImuCalibrator::ZeroJoints(const hw::SensorFrame& frame, ImuCalibration* calibration) {
  const Eigen::Vector3d f_B = calibration->R_FI(0) * (accel_mean_[0] - calibration->accel_bias_I_mps2[0]);
  if (!(f_B.norm() > 0.0)) {  // a body accelerometer reading nothing: no direction to zero on
    joint_zero_.result = JointZero::Result::kNotOnOnePlane;
    return;
  }
  const Eigen::Vector3d up_B = f_B.normalized();
  std::array<Eigen::Vector3d, 3> across_I{};
  joint_zero_.largest_tilt_rad = 0.0;
  joint_zero_.by_joint_encoders = false;
  for (int j = 1; j <= 2; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    const hw::JointEncoderSample& enc = frame.pod_joints(j);
    const bool read =
        options_.joint_encoders && enc.valid && std::isfinite(enc.alpha_rad) && std::isfinite(enc.beta_rad);
    joint_zero_.by_joint_encoders = joint_zero_.by_joint_encoders || read;
    const Eigen::Matrix3d R_BP =
        read ? model::PodRotation({enc.alpha_rad, enc.beta_rad, 0.0}) : Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d R_FI = calibration->R_FI(jj);
    const Eigen::Vector3d f_P = R_FI * (accel_mean_[jj] - calibration->accel_bias_I_mps2[jj]);
    const Eigen::Vector3d across_P = f_P - f_P.norm() * (R_BP.transpose() * up_B);
    const double tilt_rad =
        2.0 * std::asin(std::min(1.0, 0.5 * across_P.norm() / std::max(1e-9, f_P.norm())));
    joint_zero_.largest_tilt_rad = std::max(joint_zero_.largest_tilt_rad, tilt_rad);
    across_I[jj] = R_FI.transpose() * across_P;
  }
  if (joint_zero_.largest_tilt_rad > options_.joint_zero_max_rad) {
    joint_zero_.result = JointZero::Result::kNotOnOnePlane;
    return;
  }
  for (std::size_t j = 1; j <= 2; ++j) calibration->accel_bias_I_mps2[j] += across_I[j];
  joint_zero_.result = JointZero::Result::kZeroed;
}

const char* ImuCalibrator::Reason() const {
  if (phase_ == Phase::kReady) return "";
  return moved_ ? "IMU calibration: the rover moved; calibrating again, keep it still"
                : "calibrating the IMUs: keep the rover still";
}

ImuCalibration AtRestFileCalibration(const ImuCalibrator& done, const ImuCalibration& previous,
                                     double gravity_mps2) {
  ImuCalibration c = previous;
  for (std::size_t k = 0; k < 3; ++k) {
    const Eigen::Vector3d& m = done.AtRestAccelI()[k];
    if (!(m.norm() > 0.5 * gravity_mps2)) continue;  // no average: nothing learnt
    const Eigen::Vector3d up = m.normalized();
    const Eigen::Vector3d& b = previous.accel_bias_I_mps2[k];
    // The reading is the (unknown) tilt's gravity plus the offset: only its magnitude
    // against g tells the offset's share along the reading.
    c.accel_bias_I_mps2[k] = b - b.dot(up) * up + (m.norm() - gravity_mps2) * up;
  }
  c.gyro_bias_I_radps =
      done.phase() == ImuCalibrator::Phase::kReady ? done.GyroMeanI() : previous.gyro_bias_I_radps;
  return c;
}

}  // namespace rover::estimator
