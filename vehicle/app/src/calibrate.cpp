#include "calibrate.hpp"

#include <chrono>
#include <thread>
#include <vector>

#include "rover/common/format.hpp"
#include "rover/common/log.hpp"
#include "rover/common/units.hpp"
#include "rover/estimator/calibration_procedure.hpp"
#include "rover/estimator/imu_calibration.hpp"
#include "rover/model/model.hpp"
#include "rover/vehicle/imu_config.hpp"

namespace rover::vehicle {
namespace {

void LogResult(const estimator::ImuCalibration& c) {
  for (std::size_t k = 0; k < 3; ++k) {
    const Eigen::Vector3d g = c.gyro_bias_I_radps[k] * kRadToDeg;
    const Eigen::Vector3d a = c.accel_bias_I_mps2[k] * 1000.0 / 9.80665;
    ROVER_LOG_INFO(
        "  {:5} gyro offset [{:+.3f}, {:+.3f}, {:+.3f}] deg/s, accel offset [{:+.1f}, {:+.1f}, {:+.1f}] mg, "
        "yaw alignment {:+.2f} deg",
        kImuNames[k], g.x(), g.y(), g.z(), a.x(), a.y(), a.z(), c.yaw_alignment_rad[k] * kRadToDeg);
  }
}

// The wheel rates of one control period: braked at rest, the flat-floor rates of the
// procedure's motion while it turns or drives.
Status ApplyMotion(const VehicleConfig& config, hw::Plant& plant, const estimator::CalibrationMotion& motion,
                   double period_s) {
  const bool moving = motion.vx_mps != 0.0 || motion.wz_radps != 0.0;
  const model::WheelRates rates =
      moving ? model::PlanarFlatWheelRates(config.geometry, motion.vx_mps, 0.0, 0.0, motion.wz_radps)
             : model::WheelRates::Zero();
  return plant.Apply(rates, moving, period_s);
}

int WriteResult(const VehicleConfig& config, const CalibrateOptions& options, const hw::Plant& plant,
                const estimator::ImuCalibration& file) {
  const std::string header = fmt::format(
      "# IMU calibration of vehicle '{}': rover-vehicle --calibrate, {} s at rest{}{} on the {} plant.\n",
      config.vehicle_id, options.duration_s, options.turn ? ", half a turn, at rest again" : "",
      options.drive ? ", straight forward and back" : "", plant.Kind());
  if (const Status written = WriteImuCalibrationFile(options.file, file, header); !written.ok()) {
    ROVER_LOG_ERROR("{}", written.message());
    return 1;
  }
  ROVER_LOG_INFO("wrote {} (set imu.calibration_file to it):", options.file);
  LogResult(file);
  return 0;
}

}  // namespace

int Calibrate(const VehicleConfig& config, const CalibrateOptions& options, hw::Plant& plant,
              const std::atomic<bool>& stop) {
  estimator::CalibrationProcedureOptions po;
  po.rest_s = options.duration_s;
  po.turn = options.turn;
  po.drive = options.drive;
  po.gravity_mps2 = config.geometry.gravity_mps2;
  estimator::CalibrationProcedure procedure(po, config.imu.calibration);
  estimator::ImuAligner aligner;
  const double period_s = 1.0 / config.loop_rate_hz;
  const auto period = std::chrono::duration<double>(period_s);
  const double turn_s = options.turn ? po.TurnLimitS() : 0.0;
  const double drive_s = options.drive ? po.DriveS() : 0.0;
  const double budget_s = 3.0 * options.duration_s * (options.turn ? 2.0 : 1.0) + turn_s + drive_s;
  const int max_cycles = static_cast<int>(budget_s / period_s) + 1;
  ROVER_LOG_INFO("calibrating the IMUs for {} s: keep the rover still on a flat floor, wheels braked",
                 options.duration_s);
  if (options.turn) {
    ROVER_LOG_WARN("then the rover turns on the spot by half a revolution: keep 1.5 m around it clear");
  }
  if (options.drive) {
    ROVER_LOG_WARN(
        "then the rover drives {:.2f} m straight forward and back, {} times: keep 1 m ahead and behind clear",
        po.DriveLegM(), po.drive_legs / 2);
  }
  std::vector<hw::SensorFrame> frames;
  frames.reserve(64);
  int restarts_logged = 0;
  auto announced = estimator::CalibrationProcedure::Step::kFirstRest;
  estimator::CalibrationMotion motion;
  auto next = std::chrono::steady_clock::now();
  for (int cycle = 0; cycle < max_cycles && !stop.load(); ++cycle) {
    if (const Status applied = ApplyMotion(config, plant, motion, period_s); !applied.ok()) {
      ROVER_LOG_ERROR("plant: {}", applied.message());
      return 1;
    }
    plant.TakeSensorFrames(&frames);
    for (hw::SensorFrame& f : frames) {
      aligner.Align(&f);
      motion = procedure.Add(f);
    }
    frames.clear();
    if (procedure.restarts() > restarts_logged) {
      restarts_logged = procedure.restarts();
      ROVER_LOG_WARN("the rover moved during the calibration: started again ({} so far)", restarts_logged);
    }
    if (procedure.step() != announced) {
      announced = procedure.step();
      if (announced == estimator::CalibrationProcedure::Step::kSecondRest) {
        ROVER_LOG_INFO("turned {:.1f} deg: keep the rover still again", procedure.turned_rad() * kRadToDeg);
      } else if (announced == estimator::CalibrationProcedure::Step::kTurning ||
                 announced == estimator::CalibrationProcedure::Step::kDriving) {
        ROVER_LOG_INFO("{}", procedure.Status());
      }
    }
    if (procedure.step() == estimator::CalibrationProcedure::Step::kDone) {
      (void)ApplyMotion(config, plant, {}, period_s);
      return WriteResult(config, options, plant, procedure.result());
    }
    if (procedure.step() == estimator::CalibrationProcedure::Step::kFailed) {
      (void)ApplyMotion(config, plant, {}, period_s);
      ROVER_LOG_ERROR("{} (turned {:.1f} deg); nothing written", procedure.Status(),
                      procedure.turned_rad() * kRadToDeg);
      return 1;
    }
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  (void)ApplyMotion(config, plant, {}, period_s);
  ROVER_LOG_ERROR(
      "calibration failed: the rover did not stand still for {} s within {:.0f} s ({} restarts); "
      "nothing written",
      options.duration_s, budget_s, procedure.restarts());
  return 1;
}

}  // namespace rover::vehicle
