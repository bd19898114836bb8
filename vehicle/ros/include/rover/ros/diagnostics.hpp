#pragma once
// The vehicle's health as diagnostic_msgs/DiagnosticArray statuses (rt/diagnostics):
// what is OK, WARN or ERROR, with the thresholds docs/ROS2.md documents. Pure: the
// app fills DiagnosticsInput from its loop statistics, controller and estimate.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace rover::ros {

enum class Level : std::uint8_t { kOk = 0, kWarn = 1, kError = 2, kStale = 3 };

struct DiagnosticStatus {
  Level level = Level::kOk;
  std::string name;
  std::string message;
  std::string hardware_id;
  std::vector<std::pair<std::string, std::string>> values;
};

/// Thresholds (docs/ROS2.md "rt/diagnostics").
struct DiagnosticThresholds {
  double period_p99_warn = 1.2;                  ///< loop period p99 above this x nominal -> WARN
  double period_p99_error = 2.0;                 ///< ... above this x nominal -> ERROR
  double compute_p99_warn = 0.5;                 ///< compute p99 above this fraction of the period -> WARN
  double estimator_alpha_sigma_warn_rad = 0.05;  ///< passive-joint std above this -> WARN
  double estimator_gamma_sigma_warn_rad = 0.35;  ///< contact-angle std above this -> WARN
};

/// Everything one diagnostics period says; counters are the deltas over the period.
struct DiagnosticsInput {
  std::string hardware_id;  ///< vehicle_id
  // Loop timing.
  double loop_rate_hz = 100.0;
  double period_p50_s = 0.0, period_p99_s = 0.0, period_max_s = 0.0;
  double compute_p99_s = 0.0;
  uint64_t missed_deadlines = 0;  ///< during the period
  uint64_t cycles = 0;            ///< total
  // Watchdog and mode.
  std::string mode;  ///< control::ModeName
  std::string mode_detail;
  bool watchdog_stopped = false;  ///< STOPPED_NO_COMMAND
  bool estop_latched = false;
  uint64_t watchdog_trips = 0;  ///< total
  // Command source.
  std::string source;  ///< "rover/cmd", "cmd_vel", "" (none)
  double command_rate_hz = 0.0;
  double command_age_s = -1.0;
  uint64_t rejected = 0;                ///< non-finite + stale during the period
  uint64_t rejected_stale_cmd_vel = 0;  ///< stamped cmd_vel rejected during the period
  uint64_t rejected_total = 0;
  bool ever_commanded = false;
  bool event_driven = false;
  // Estimator.
  bool estimate_valid = false;
  bool front_in_contact = true, rear_in_contact = true;
  double alpha_sigma_max_rad = 0.0;  ///< largest passive-joint std (alpha, beta) of the pods
  double gamma_sigma_max_rad = 0.0;  ///< largest contact-angle std of the pods
  bool singular = false;
  // Plant.
  std::string plant_kind;
  bool plant_healthy = true;
  std::string plant_detail;
};

/// Five statuses, in this order: "<prefix>control loop", "watchdog", "command source",
/// "estimator", "plant" (names prefixed with `name_prefix`, e.g. "rover-vehicle: ").
[[nodiscard]] std::vector<DiagnosticStatus> BuildDiagnostics(const DiagnosticsInput& in,
                                                             const DiagnosticThresholds& th,
                                                             const std::string& name_prefix);

}  // namespace rover::ros
