#pragma once
// rover-vehicle --calibrate FILE: the documented calibration procedure (docs/SENSORS.md
// "Calibration procedure"). Over the configured plant, wheels braked, it averages every
// IMU at rest and writes the offsets a start-up cannot find into a calibration file.
#include <atomic>
#include <string>

#include "rover/hw/plant.hpp"
#include "rover/vehicle/config.hpp"

namespace rover::vehicle {

struct CalibrateOptions {
  std::string file;          ///< the calibration file to write
  double duration_s = 10.0;  ///< at rest this long
};

/// Runs the procedure on `plant` (configured and active). 0 when the file was written;
/// 1 when the rover did not stand still long enough within three times the duration
/// (or `stop` was set), or the file could not be written.
int Calibrate(const VehicleConfig& config, const CalibrateOptions& options, hw::Plant& plant,
              const std::atomic<bool>& stop);

}  // namespace rover::vehicle
