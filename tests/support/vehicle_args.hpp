#pragma once
// rover-vehicle's command line in multi-process tests, with its timeouts and rates
// written out: a test's timing assertions are about these numbers, not about whatever
// config/vehicle.toml says today.
#include <string>
#include <vector>

namespace rover::testing {

/// The vehicle's timing in every stack test, passed on its command line.
inline constexpr double kCmdTimeoutS = 0.25;
inline constexpr double kLoopRateHz = 100.0;
inline constexpr double kPeriodS = 1.0 / kLoopRateHz;
inline constexpr double kStateRateHz = 50.0;

/// rover-vehicle on `domain` with the timing above, then `extra`.
inline std::vector<std::string> VehicleArgv(const std::string& vehicle_bin, int domain,
                                            const std::vector<std::string>& extra = {}) {
  // The constants above, as the flags spell them.
  std::vector<std::string> argv{vehicle_bin,    "--domain", std::to_string(domain), "--rate", "100",
                                "--state-rate", "50",       "--cmd-timeout",        "0.25"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

}  // namespace rover::testing
