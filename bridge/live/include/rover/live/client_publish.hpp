#pragma once
// What a Foxglove client may publish, and the conversion of its messages (json as
// Foxglove's Teleop and Publish panels send them, or cdr) into the contract's typed
// samples. Only three topics can ever be opened to clients: rt/cmd_vel, rt/rover/cmd
// and rt/rover/estop, and each only when the operator of the bridge allows it
// (--allow-publish). Pure: the caller publishes the result on DDS.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "geometry_msgs.h"
#include "rover/common/status.hpp"
#include "rover_msgs.h"

namespace rover::live {

/// A sample ready to publish on the topic it belongs to.
using PublishSample =
    std::variant<geometry_msgs::msg::dds_::Twist_, rover::msg::BodyTwistCommand, rover::msg::EmergencyStop>;

/// The topics a client may ever publish on ("rt/cmd_vel", "rt/rover/cmd", "rt/rover/estop").
[[nodiscard]] const std::vector<std::string>& PublishableTopics();
[[nodiscard]] bool IsPublishable(std::string_view topic);

struct ConvertContext {
  std::int64_t now_ns = 0;  ///< fills a missing stamp_ns (the bridge's clock)
  std::string default_operator_id = "foxglove";
};

/// Converts one client message on `topic` with `encoding` ("json" or "cdr"). Every
/// problem is a Status whose message names the field or the reason: a topic that is
/// not publishable (kPermissionDenied), text that is not JSON (kParseError), unknown or
/// wrong-typed fields, non-finite numbers or CDR that does not decode
/// (kInvalidArgument), an encoding other than json or cdr (kUnsupported).
[[nodiscard]] Result<PublishSample> ConvertClientMessage(std::string_view topic, std::string_view encoding,
                                                         const std::byte* data, std::size_t size,
                                                         const ConvertContext& context);

}  // namespace rover::live
