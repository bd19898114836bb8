#include "rover/estimator/calibration_procedure.hpp"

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

double CalibrationProcedure::Add(const hw::SensorFrame& frame) {
  const double dt = frame.dt_s > 0.0 ? frame.dt_s : 0.0;
  if (step_ == Step::kTurning || step_ == Step::kSecondRest) {
    // The body's yaw from its gyro, offsets from the first average, turned into B.
    if (frame.body_imu.valid) {
      const Eigen::Vector3d w_B =
          previous_.mounting[0].R_FI() * (frame.body_imu.gyro_radps - first_.GyroMeanI()[0]);
      turned_rad_ += w_B.z() * dt;
    }
  }
  switch (step_) {
    case Step::kFirstRest:
      if (first_.Add(frame, &scratch_) != ImuCalibrator::Phase::kReady) return 0.0;
      if (!options_.turn) {
        result_ = AtRestFileCalibration(first_, previous_, options_.gravity_mps2);
        step_ = Step::kDone;
        return 0.0;
      }
      step_ = Step::kTurning;
      return options_.turn_rate_radps;
    case Step::kTurning: {
      turning_s_ += dt;
      if (std::abs(turned_rad_) >= options_.turn_rad) {
        step_ = Step::kSecondRest;
        return 0.0;
      }
      if (turning_s_ > options_.TurnLimitS()) {
        step_ = Step::kFailed;
        return 0.0;
      }
      return options_.turn_rate_radps;
    }
    case Step::kSecondRest:
      if (second_.Add(frame, &scratch_) == ImuCalibrator::Phase::kReady) Finish();
      return 0.0;
    case Step::kDone:
    case Step::kFailed: return 0.0;
  }
  return 0.0;
}

void CalibrationProcedure::Finish() {
  if (std::abs(std::abs(turned_rad_) - kPi) > kTurnToleranceRad) {
    step_ = Step::kFailed;
    return;
  }
  result_ = TwoPositionFileCalibration(first_, second_, previous_, options_.gravity_mps2);
  step_ = Step::kDone;
}

const char* CalibrationProcedure::Status() const {
  switch (step_) {
    case Step::kFirstRest: return first_.Reason();
    case Step::kTurning: return "IMU calibration: turning on the spot by half a revolution";
    case Step::kSecondRest: return second_.Reason();
    case Step::kDone: return "";
    case Step::kFailed:
      return turning_s_ > 0.0 && std::abs(turned_rad_) < options_.turn_rad
                 ? "IMU calibration failed: the rover did not turn (blocked, or its wheels slip on the spot)"
                 : "IMU calibration failed: the rover did not turn by half a revolution (+-30 deg)";
  }
  return "";
}

ImuCalibration TwoPositionFileCalibration(const ImuCalibrator& first, const ImuCalibrator& second,
                                          const ImuCalibration& previous, double gravity_mps2) {
  ImuCalibration c = previous;
  for (std::size_t k = 0; k < 3; ++k) {
    const Eigen::Matrix3d R_FI = previous.mounting[k].R_FI();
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
