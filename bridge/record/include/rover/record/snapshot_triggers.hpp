#pragma once
// When a recorder in snapshot mode writes a file (docs/MCAP.md "Snapshot mode"): the
// recorded samples that mean an incident, decoded as they pass the writer thread.
//   estop        an EmergencyStop with engaged = true, published after the recorder started
//                (a latched one delivered at discovery is old news)
//   stop         a vehicle leaving DRIVING or DEGRADED for STOPPED_NO_COMMAND (command
//                timeout), ESTOP, or STOPPED for any reason but the operator's own stop
//   diagnostics  a ROS 2 diagnostic status (rt/diagnostics) turning ERROR
//   request      a SnapshotRequest on rt/rover/bridge/snapshot (always on)
// plus SIGUSR1 in rover-bridge record (Recorder::TriggerSnapshot, kind "signal").
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "rover/common/status.hpp"

namespace rover::record {

enum class TriggerKind { kSignal, kRequest, kEstop, kStop, kDiagnostics };

/// "signal", "request", "estop", "stop", "diagnostics".
[[nodiscard]] std::string_view TriggerKindName(TriggerKind kind);

/// The automatic triggers that are on (request and signal always are).
struct AutoTriggers {
  bool estop = true;
  bool stop = true;
  bool diagnostics = true;
};

/// "estop,stop,diagnostics" (any subset, any order) or "none"; kInvalidArgument naming
/// the unknown word.
[[nodiscard]] Result<AutoTriggers> ParseAutoTriggers(std::string_view list);

struct SnapshotTrigger {
  std::uint64_t time_ns = 0;  ///< log time of the sample that fired it (signal: when it came)
  TriggerKind kind = TriggerKind::kSignal;
  std::string reason;  ///< human-readable: "e-stop by op1: button", "rover1: command timeout"
};

class TriggerDetector {
 public:
  /// Samples published before `started_ns` never fire (their incident is not ours).
  TriggerDetector(AutoTriggers triggers, std::uint64_t started_ns);

  /// Whether samples of this topic can fire at all (a recorder subscribes to these even
  /// when its topic filter leaves them out of the file).
  [[nodiscard]] bool Watches(std::string_view topic) const;

  /// The trigger one sample fires, if any. Bytes that do not decode fire nothing.
  [[nodiscard]] std::optional<SnapshotTrigger> Check(std::string_view topic, std::uint64_t log_time_ns,
                                                     std::uint64_t publish_time_ns, const std::byte* data,
                                                     std::size_t size);

 private:
  std::optional<SnapshotTrigger> CheckState(std::uint64_t log_time_ns, const std::byte* data,
                                            std::size_t size);
  std::optional<SnapshotTrigger> CheckDiagnostics(std::uint64_t log_time_ns, const std::byte* data,
                                                  std::size_t size);

  AutoTriggers triggers_;
  std::uint64_t started_ns_;
  std::map<std::string, int> mode_by_vehicle_;      // the last VehicleMode seen, per vehicle_id
  std::map<std::string, int> level_by_diagnostic_;  // the last level seen, per status name
};

}  // namespace rover::record
