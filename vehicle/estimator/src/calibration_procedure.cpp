#include "rover/estimator/calibration_procedure.hpp"

#include <algorithm>
#include <cmath>

namespace rover::estimator {
namespace {

constexpr double kPi = 3.14159265358979323846;
// A turn this far from half a revolution leaves too much of the floor's tilt in the
// mean of the two readings (1 - cos(30 deg) = 13 % of it).
constexpr double kTurnToleranceRad = 30.0 * kPi / 180.0;

ImuCalibratorOptions RestOptions(const CalibrationProcedureOptions& o) {
  ImuCalibratorOptions r;
  r.startup_s = o.rest_s;
  return r;
}

}  // namespace

CalibrationProcedure::CalibrationProcedure(CalibrationProcedureOptions options,
                                           const ImuCalibration& previous)
    : options_(options),
      previous_(previous),
      first_(RestOptions(options)),
      second_(RestOptions(options)),
      scratch_(previous),
      result_(previous) {}

CalibrationMotion CalibrationProcedure::Add(const hw::SensorFrame& frame) {
  const double dt = frame.dt_s > 0.0 ? frame.dt_s : 0.0;
  if (step_ == Step::kTurning || step_ == Step::kSecondRest) {
    // The body's yaw from its gyro, offsets from the first average, turned into B.
    if (frame.body_imu.valid) {
      const Eigen::Vector3d w_B = previous_.R_FI(0) * (frame.body_imu.gyro_radps - first_.GyroMeanI()[0]);
      turned_rad_ += w_B.z() * dt;
    }
  }
  switch (step_) {
    case Step::kFirstRest:
      if (first_.Add(frame, &scratch_) != ImuCalibrator::Phase::kReady) return {};
      if (!options_.turn) {
        result_ = AtRestFileCalibration(first_, previous_, options_.gravity_mps2);
        step_ = options_.drive ? Step::kDriving : Step::kDone;
        return {};
      }
      step_ = Step::kTurning;
      return {0.0, options_.turn_rate_radps};
    case Step::kTurning: {
      turning_s_ += dt;
      if (std::abs(turned_rad_) >= options_.turn_rad) {
        step_ = Step::kSecondRest;
        return {};
      }
      if (turning_s_ > options_.TurnLimitS()) {
        step_ = Step::kFailed;
        failure_ = "IMU calibration failed: the rover did not turn (blocked, or its wheels slip on the spot)";
        return {};
      }
      return {0.0, options_.turn_rate_radps};
    }
    case Step::kSecondRest:
      if (second_.Add(frame, &scratch_) == ImuCalibrator::Phase::kReady) FinishAverages();
      return {};
    case Step::kDriving: return Drive(frame, dt);
    case Step::kDone:
    case Step::kFailed: return {};
  }
  return {};
}

void CalibrationProcedure::FinishAverages() {
  if (std::abs(std::abs(turned_rad_) - kPi) > kTurnToleranceRad) {
    step_ = Step::kFailed;
    failure_ = "IMU calibration failed: the rover did not turn by half a revolution (+-30 deg)";
    return;
  }
  result_ = TwoPositionFileCalibration(first_, second_, previous_, options_.gravity_mps2);
  step_ = options_.drive ? Step::kDriving : Step::kDone;
}

// Legs of drive_leg_s driving, each followed by as long at rest, alternately forward and
// back: the rover ends where it started. Every frame of it goes into the fits, the rests
// too (they hold the readings' means).
CalibrationMotion CalibrationProcedure::Drive(const hw::SensorFrame& frame, double dt) {
  const hw::ImuSample* imus[3] = {&frame.body_imu, &frame.front_imu, &frame.rear_imu};
  for (std::size_t k = 0; k < 3; ++k) {
    if (!imus[k]->valid) continue;
    yaw_fits_[k].Add(previous_.R_FI(k) * imus[k]->accel_mps2);
  }
  driving_s_ += dt;
  if (driving_s_ >= options_.DriveS()) {
    FinishDrive();
    return {};
  }
  const auto leg = static_cast<int>(driving_s_ / (2.0 * options_.drive_leg_s));
  const double in_leg_s = driving_s_ - 2.0 * options_.drive_leg_s * leg;
  // A trapezoid: speeding up and slowing down at drive_accel_mps2, smooth enough for
  // every wheel to follow, so the readings are the rover's acceleration, not a jolt.
  const double speed_mps = std::min({options_.drive_speed_mps, options_.drive_accel_mps2 * in_leg_s,
                                     options_.drive_accel_mps2 * (options_.drive_leg_s - in_leg_s)});
  if (!(speed_mps > 0.0)) return {};
  return {leg % 2 == 0 ? speed_mps : -speed_mps, 0.0};
}

void CalibrationProcedure::FinishDrive() {
  for (std::size_t k = 0; k < 3; ++k) {
    if (!(yaw_fits_[k].AlongRms() >= options_.drive_min_accel_rms_mps2)) {
      step_ = Step::kFailed;
      failure_ = "IMU calibration failed: the rover did not drive (an IMU read no acceleration along x)";
      return;
    }
    const double yaw_rad = previous_.yaw_alignment_rad[k] + yaw_fits_[k].YawRad();
    if (!(std::abs(yaw_rad) <= options_.drive_max_yaw_alignment_rad)) {
      step_ = Step::kFailed;
      failure_ =
          "IMU calibration failed: an IMU's axes are more than 5 deg off its frame's about z (its mounting "
          "in the config is not the IMU's, or the rover turned while it drove)";
      return;
    }
    result_.yaw_alignment_rad[k] = yaw_rad;
  }
  step_ = Step::kDone;
}

const char* CalibrationProcedure::Status() const {
  switch (step_) {
    case Step::kFirstRest: return first_.Reason();
    case Step::kTurning: return "IMU calibration: turning on the spot by half a revolution";
    case Step::kSecondRest: return second_.Reason();
    case Step::kDriving: return "IMU calibration: driving straight forward and back";
    case Step::kDone: return "";
    case Step::kFailed: return failure_;
  }
  return "";
}

void YawAlignmentFit::Add(const Eigen::Vector3d& f_F) {
  n_ += 1.0;
  sum_ += f_F;
  sum_outer_ += f_F * f_F.transpose();
}

double YawAlignmentFit::AlongRms() const {
  if (n_ < 2.0) return 0.0;
  const double mean_x = sum_.x() / n_;
  return std::sqrt(std::max(0.0, sum_outer_(0, 0) / n_ - mean_x * mean_x));
}

// Axes turned by yaw about z read an acceleration a along x as (a cos yaw, -a sin yaw):
// the slope of y on x (z held) is -tan(yaw).
double YawAlignmentFit::YawRad() const {
  if (n_ < 3.0) return 0.0;
  const Eigen::Matrix3d cov = sum_outer_ / n_ - (sum_ / n_) * (sum_ / n_).transpose();
  Eigen::Matrix2d xz;
  xz << cov(0, 0), cov(0, 2), cov(2, 0), cov(2, 2);
  const Eigen::Vector2d xz_y(cov(0, 1), cov(2, 1));
  if (!(std::abs(xz.determinant()) > 0.0)) return 0.0;
  const Eigen::Vector2d slopes = xz.inverse() * xz_y;
  return -std::atan(slopes.x());
}

ImuCalibration TwoPositionFileCalibration(const ImuCalibrator& first, const ImuCalibrator& second,
                                          const ImuCalibration& previous, double gravity_mps2) {
  ImuCalibration c = previous;
  for (std::size_t k = 0; k < 3; ++k) {
    const Eigen::Matrix3d R_FI = previous.R_FI(k);
    const Eigen::Vector3d m1_F = R_FI * first.AtRestAccelI()[k];
    const Eigen::Vector3d m2_F = R_FI * second.AtRestAccelI()[k];
    if (!(m1_F.norm() > 0.5 * gravity_mps2) || !(m2_F.norm() > 0.5 * gravity_mps2)) continue;
    // The tilt's gravity flips horizontally with the turn: the mean keeps the offset.
    const Eigen::Vector2d h = 0.5 * (m1_F + m2_F).head<2>();
    // Vertically: each reading's magnitude, less the offset, is g.
    double z_sum = 0.0;
    bool ok = true;
    for (const Eigen::Vector3d& m : {m1_F, m2_F}) {
      const double horizontal2 = (m.head<2>() - h).squaredNorm();
      const double vertical2 = gravity_mps2 * gravity_mps2 - horizontal2;
      ok = ok && vertical2 > 0.0;
      z_sum += m.z() - std::sqrt(std::max(0.0, vertical2));
    }
    if (!ok) continue;
    const Eigen::Vector3d b_F(h.x(), h.y(), 0.5 * z_sum);
    c.accel_bias_I_mps2[k] = R_FI.transpose() * b_F;
  }
  c.gyro_bias_I_radps = second.GyroMeanI();
  return c;
}

}  // namespace rover::estimator
