#pragma once
// Wire types (rover::msg, idl/msg/rover_msgs.idl) -> the dashboard's plain input
// (rover::dashboard, operator/dashboard/README.md), and the operator's commands
// -> wire types. No DDS entities here, only the generated data types, so the
// conversions are unit-tested without a participant.
#include <string>

#include "foxglove_msgs.h"
#include "rover/dashboard/dashboard_input.hpp"
#include "rover/operator/commands.hpp"
#include "rover/operator/link_health.hpp"
#include "rover_msgs.h"

namespace rover::op {

/// MODE_STARTING..MODE_DEGRADED -> Mode::kStarting..kDegraded; a value outside
/// the enum (a newer or corrupt sender) -> kNoState, so the banner says NO DATA.
[[nodiscard]] dashboard::Mode FromIdl(msg::VehicleMode mode);
/// "DRIVING", "STOPPED_NO_COMMAND", ... for logs ("UNKNOWN(7)" outside the enum).
[[nodiscard]] std::string ModeText(msg::VehicleMode mode);

/// Field by field; sigmas are sqrt of the variances (a negative or non-finite
/// variance gives NaN = "no data"), command_age_s < 0 (never) stays as sent.
[[nodiscard]] dashboard::VehicleView FromIdl(const msg::VehicleState& state);
/// Terrain profiles of unequal length are cut to the shorter one.
[[nodiscard]] dashboard::DescriptionView FromIdl(const msg::VehicleDescription& description);
[[nodiscard]] dashboard::DiagnosticsView FromIdl(const msg::Diagnostics& diagnostics);
/// The prediction's samples and risers up to the dashboard's capacities (the IDL's
/// bounds); an invalid prediction keeps its reason and drops any samples it carries;
/// warning_level outside 0..2 is clamped. age_s stays NaN: the receiver's clock fills it.
[[nodiscard]] dashboard::PredictionView FromIdl(const msg::Prediction& prediction);

/// The operator's own link measurement for the dashboard: values that do not
/// exist yet (no state received) are NaN ("no data").
[[nodiscard]] dashboard::LinkHealth ToLinkHealth(const LinkSnapshot& link, double command_rate_hz,
                                                 uint64_t commands_sent, std::string input_source,
                                                 std::string input_detail);

void ToIdl(const OutgoingCommand& command, const std::string& vehicle_id, const std::string& operator_id,
           msg::BodyTwistCommand* out);
void ToIdl(const OutgoingEstop& estop, const std::string& vehicle_id, const std::string& operator_id,
           msg::EmergencyStop* out);
/// JPEG/PNG bytes as Foxglove's CompressedImage, stamped with the wall time.
void ToIdl(const std::vector<uint8_t>& bytes, const std::string& format, int64_t wall_ns,
           const std::string& frame_id, foxglove::CompressedImage* out);

}  // namespace rover::op
