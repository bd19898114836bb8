#include "calibrate.hpp"

#include <chrono>
#include <thread>
#include <vector>

#include "rover/common/format.hpp"
#include "rover/common/log.hpp"
#include "rover/common/units.hpp"
#include "rover/estimator/imu_calibration.hpp"
#include "rover/vehicle/imu_config.hpp"

namespace rover::vehicle {
namespace {

void LogResult(const estimator::ImuCalibration& c) {
  for (std::size_t k = 0; k < 3; ++k) {
    const Eigen::Vector3d g = c.gyro_bias_I_radps[k] * kRadToDeg;
    const Eigen::Vector3d a = c.accel_bias_I_mps2[k] * 1000.0 / 9.80665;
    ROVER_LOG_INFO(
        "  {:5} gyro offset [{:+.3f}, {:+.3f}, {:+.3f}] deg/s, accel offset [{:+.1f}, {:+.1f}, {:+.1f}] mg",
        kImuNames[k], g.x(), g.y(), g.z(), a.x(), a.y(), a.z());
  }
}

}  // namespace

int Calibrate(const VehicleConfig& config, const CalibrateOptions& options, hw::Plant& plant,
              const std::atomic<bool>& stop) {
  estimator::ImuCalibratorOptions co;
  co.startup_s = options.duration_s;
  estimator::ImuCalibrator calibrator(co);
  estimator::ImuCalibration found = config.imu.calibration;
  const double period_s = 1.0 / config.loop_rate_hz;
  const auto period = std::chrono::duration<double>(period_s);
  const int max_cycles = static_cast<int>(3.0 * options.duration_s / period_s) + 1;
  ROVER_LOG_INFO("calibrating the IMUs for {} s: keep the rover still on a flat floor, wheels braked",
                 options.duration_s);
  std::vector<hw::SensorFrame> frames;
  frames.reserve(64);
  int restarts_logged = 0;
  auto next = std::chrono::steady_clock::now();
  for (int cycle = 0; cycle < max_cycles && !stop.load(); ++cycle) {
    if (const Status applied = plant.Apply(model::WheelRates::Zero(), false, period_s); !applied.ok()) {
      ROVER_LOG_ERROR("plant: {}", applied.message());
      return 1;
    }
    plant.TakeSensorFrames(&frames);
    for (const hw::SensorFrame& f : frames) calibrator.Add(f, &found);
    frames.clear();
    if (calibrator.restarts() > restarts_logged) {
      restarts_logged = calibrator.restarts();
      ROVER_LOG_WARN("the rover moved during the calibration: started again ({} so far)", restarts_logged);
    }
    if (calibrator.phase() == estimator::ImuCalibrator::Phase::kReady) {
      const estimator::ImuCalibration file =
          estimator::AtRestFileCalibration(calibrator, config.imu.calibration, config.geometry.gravity_mps2);
      const std::string header = fmt::format(
          "# IMU calibration of vehicle '{}': rover-vehicle --calibrate, {} s at rest on the {} plant.\n",
          config.vehicle_id, options.duration_s, plant.Kind());
      if (const Status written = WriteImuCalibrationFile(options.file, file, header); !written.ok()) {
        ROVER_LOG_ERROR("{}", written.message());
        return 1;
      }
      ROVER_LOG_INFO("wrote {} (set imu.calibration_file to it):", options.file);
      LogResult(file);
      return 0;
    }
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  ROVER_LOG_ERROR(
      "calibration failed: the rover did not stand still for {} s within {} s ({} restarts); "
      "nothing written",
      options.duration_s, 3.0 * options.duration_s, calibrator.restarts());
  return 1;
}

}  // namespace rover::vehicle
