#include "rover/record/snapshot_triggers.hpp"

#include "ros2_msgs.h"
#include "rover/dds/cdr.hpp"
#include "rover/idl/topics.hpp"
#include "rover_msgs.h"

namespace rover::record {

std::string_view TriggerKindName(TriggerKind kind) {
  switch (kind) {
    case TriggerKind::kSignal: return "signal";
    case TriggerKind::kRequest: return "request";
    case TriggerKind::kEstop: return "estop";
    case TriggerKind::kStop: return "stop";
    case TriggerKind::kDiagnostics: return "diagnostics";
  }
  return "signal";
}

Result<AutoTriggers> ParseAutoTriggers(std::string_view list) {
  AutoTriggers out{false, false, false};
  if (list == "none") return out;
  while (!list.empty()) {
    const std::size_t comma = list.find(',');
    const std::string_view word = list.substr(0, comma);
    if (word == "estop") {
      out.estop = true;
    } else if (word == "stop") {
      out.stop = true;
    } else if (word == "diagnostics") {
      out.diagnostics = true;
    } else {
      return Status(StatusCode::kInvalidArgument, "unknown snapshot trigger '" + std::string(word) +
                                                      "' (estop, stop, diagnostics, or none)");
    }
    list = comma == std::string_view::npos ? std::string_view() : list.substr(comma + 1);
  }
  return out;
}

TriggerDetector::TriggerDetector(AutoTriggers triggers, std::uint64_t started_ns)
    : triggers_(triggers), started_ns_(started_ns) {}

bool TriggerDetector::Watches(std::string_view topic) const {
  return topic == topics::kSnapshotRequest.name || (triggers_.estop && topic == topics::kEstop.name) ||
         (triggers_.stop && topic == topics::kState.name) ||
         (triggers_.diagnostics && topic == topics::kRosDiagnostics.name);
}

std::optional<SnapshotTrigger> TriggerDetector::Check(std::string_view topic, std::uint64_t log_time_ns,
                                                      std::uint64_t publish_time_ns, const std::byte* data,
                                                      std::size_t size) {
  if (!Watches(topic)) return std::nullopt;
  if (topic == topics::kState.name) return CheckState(log_time_ns, data, size);
  if (topic == topics::kRosDiagnostics.name) return CheckDiagnostics(log_time_ns, data, size);
  // A request or an e-stop from before the recorder started (a latched e-stop delivered
  // at discovery) is not this recorder's incident.
  if (publish_time_ns != 0 && publish_time_ns < started_ns_) return std::nullopt;
  if (topic == topics::kSnapshotRequest.name) {
    const auto request = dds::FromCdr<rover::msg::SnapshotRequest>(data, size);
    if (!request.ok()) return std::nullopt;
    return SnapshotTrigger{log_time_ns, TriggerKind::kRequest,
                           "requested by " + request->requester_id() + ": " + request->reason()};
  }
  const auto estop = dds::FromCdr<rover::msg::EmergencyStop>(data, size);
  if (!estop.ok() || !estop->engaged()) return std::nullopt;
  return SnapshotTrigger{
      log_time_ns, TriggerKind::kEstop,
      "e-stop of " + estop->vehicle_id() + " by " + estop->operator_id() + ": " + estop->reason()};
}

std::optional<SnapshotTrigger> TriggerDetector::CheckState(std::uint64_t log_time_ns, const std::byte* data,
                                                           std::size_t size) {
  const auto state = dds::FromCdr<rover::msg::VehicleState>(data, size);
  if (!state.ok()) return std::nullopt;
  const int mode = static_cast<int>(state->mode());
  const auto [it, first] = mode_by_vehicle_.try_emplace(state->vehicle_id(), mode);
  const int before = it->second;
  it->second = mode;
  if (first || (before != rover::msg::MODE_DRIVING && before != rover::msg::MODE_DEGRADED))
    return std::nullopt;
  const std::string& detail = state->mode_detail();
  const std::string who = state->vehicle_id() + ": ";
  switch (state->mode()) {
    case rover::msg::MODE_STOPPED_NO_COMMAND:
      return SnapshotTrigger{log_time_ns, TriggerKind::kStop, who + "command timeout (" + detail + ")"};
    case rover::msg::MODE_ESTOP:
      return SnapshotTrigger{log_time_ns, TriggerKind::kStop, who + "stopped by an e-stop"};
    case rover::msg::MODE_STOPPED:
      // The operator's own stop ("operator sent enable = false") is no incident.
      if (detail.rfind("operator", 0) == 0) return std::nullopt;
      return SnapshotTrigger{log_time_ns, TriggerKind::kStop, who + "stopped: " + detail};
    default: return std::nullopt;
  }
}

std::optional<SnapshotTrigger> TriggerDetector::CheckDiagnostics(std::uint64_t log_time_ns,
                                                                 const std::byte* data, std::size_t size) {
  const auto array = dds::FromCdr<diagnostic_msgs::msg::dds_::DiagnosticArray_>(data, size);
  if (!array.ok()) return std::nullopt;
  constexpr int kError = 2;  // diagnostic_msgs/DiagnosticStatus ERROR
  std::optional<SnapshotTrigger> fired;
  for (const auto& status : array->status()) {
    const int level = status.level();
    const auto [it, first] = level_by_diagnostic_.try_emplace(status.name(), level);
    const int before = it->second;
    it->second = level;
    // A status already in error when first seen is the state the recorder found, not an
    // event; only a change into ERROR fires (the first of a message is enough).
    if (!first && level == kError && before != kError && !fired) {
      fired = SnapshotTrigger{log_time_ns, TriggerKind::kDiagnostics,
                              "diagnostics error: " + status.name() + ": " + status.message()};
    }
  }
  return fired;
}

}  // namespace rover::record
