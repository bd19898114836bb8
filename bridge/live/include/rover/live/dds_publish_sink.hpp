#pragma once
// The DDS side of client publishing: a PublishSink (rover/live/server.hpp) that
// publishes a converted client message with its topic's own QoS (topics.hpp). Writers
// exist only for the topics the bridge's operator allowed (--allow-publish), so a
// topic that was not allowed has no DDS writer at all.
#include <memory>
#include <string>
#include <vector>

#include "geometry_msgsPubSubTypes.h"
#include "rover/common/status.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/dds/participant.hpp"
#include "rover/live/server.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::live {

class DdsPublishSink final : public PublishSink {
 public:
  /// A writer for each allowed topic among the publishable ones (others are ignored:
  /// the server refuses them), or the first writer's failure (kInternal).
  [[nodiscard]] static Result<std::unique_ptr<DdsPublishSink>> Create(
      dds::Participant& participant, const std::vector<std::string>& allowed);

  /// kUnavailable when the sample's topic has no writer here, the sample is of another
  /// topic's type, or DDS refused it.
  [[nodiscard]] Status Publish(const std::string& topic, const PublishSample& sample) override;

 private:
  DdsPublishSink() = default;

  std::unique_ptr<dds::Writer<geometry_msgs::msg::dds_::Twist_PubSubType>> cmd_vel_;
  std::unique_ptr<dds::Writer<rover::msg::BodyTwistCommandPubSubType>> cmd_;
  std::unique_ptr<dds::Writer<rover::msg::EmergencyStopPubSubType>> estop_;
};

}  // namespace rover::live
