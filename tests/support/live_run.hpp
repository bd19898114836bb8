#pragma once
// One closed-loop run of the live stack, as a user runs it, scored from its recording:
// rover-bridge records, rover-vehicle drives on its estimate (joint encoders off, from
// rest) over the in-process simulator (plant "sim") or over rover-sim as a second
// process behind the driver contract (plant "dds"), and test_commander sends a constant
// body twist until the rover has covered `distance_m` on the course (watched on
// rt/rover/sim/truth) or `timeout_s` passed. Every process is stopped (SIGINT) before
// the recording is scored (run_score.hpp). For the integration tests and the
// closed-loop benchmark alike.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "process.hpp"
#include "run_score.hpp"

namespace rover::testing {

struct LiveBinaries {
  std::string vehicle, sim, bridge, commander;
};

/// config/imu-calibration.toml of the source tree: the simulated IMU units' calibration.
std::string ShippedImuCalibrationFile();

struct LiveRunOptions {
  std::string plant = "sim";  ///< "sim": in process; "dds": over rover-sim
  std::string course = "step40";
  uint32_t seed = 1;
  double vx_mps = 0.3;
  double distance_m = 5.0;                ///< stop once O moved this far along the course
  double timeout_s = 60.0;                ///< ... or after this long driving
  std::vector<std::string> sim_args;      ///< rover-sim's extra arguments (faults)
  std::vector<std::string> vehicle_args;  ///< rover-vehicle's extra arguments
  /// The vehicle's IMU calibration file (--imu-calibration): by default the shipped one
  /// of the simulated IMU units (config/imu-calibration.toml), which both plants fit;
  /// "" for none.
  std::string imu_calibration_file = ShippedImuCalibrationFile();
  /// Record the plant interface and the diagnostics too (ReadPlantStream).
  bool record_plant = false;
  /// A process misbehaving in a way the sim cannot: called `after_s` into the drive with
  /// rover-sim's process (nullptr with plant "sim") and rover-vehicle's, e.g. to kill
  /// the driver or to stop one of them for a while.
  std::function<void(Process* sim, Process* vehicle)> during_drive;
  double during_drive_after_s = 0.0;
  int domain = 0;
  std::string out_dir;  ///< the recording and the logs go here
};

struct LiveRunResult {
  bool ok = false;
  std::string error;  ///< why not ok, with the processes' log tails
  RunScore score;
  std::string recording;
  std::string vehicle_log;
  std::string sim_log;
  double driving_s = 0.0;  ///< from the first command to the stop
};

LiveRunResult RunClosedLoop(const LiveBinaries& binaries, const LiveRunOptions& options);

}  // namespace rover::testing
