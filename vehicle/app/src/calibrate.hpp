#pragma once
// rover-vehicle --calibrate FILE: the documented calibration procedure (docs/SENSORS.md
// "Calibration procedure"). Over the configured plant, wheels braked, it averages every
// IMU at rest (and, with the turn, turns on the spot by half a revolution and averages
// again; with the drive, drives straight forward and back) and writes what a start-up
// cannot find into a calibration file.
#include <atomic>
#include <string>

#include "rover/hw/plant.hpp"
#include "rover/vehicle/config.hpp"

namespace rover::vehicle {

struct CalibrateOptions {
  std::string file;          ///< the calibration file to write
  double duration_s = 10.0;  ///< at rest this long (each time)
  /// Turn on the spot by half a revolution between two averages at rest: the
  /// accelerometers' horizontal offsets become observable (the rover moves).
  bool turn = false;
  /// Then drive straight forward and back: each IMU's yaw alignment becomes observable
  /// (the rover moves).
  bool drive = false;
};

/// Runs the procedure on `plant` (configured and active). 0 when the file was written;
/// 1 when the rover did not stand still long enough within three times the duration
/// (or `stop` was set), did not turn or drive, or the file could not be written.
int Calibrate(const VehicleConfig& config, const CalibrateOptions& options, hw::Plant& plant,
              const std::atomic<bool>& stop);

}  // namespace rover::vehicle
