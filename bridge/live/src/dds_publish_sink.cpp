#include "rover/live/dds_publish_sink.hpp"

#include "rover/idl/topics.hpp"

namespace rover::live {

Result<std::unique_ptr<DdsPublishSink>> DdsPublishSink::Create(dds::Participant& participant,
                                                               const std::vector<std::string>& allowed) {
  std::unique_ptr<DdsPublishSink> self(new DdsPublishSink());
  for (const auto& topic : allowed) {
    if (topic == topics::kCmdVel.name && !self->cmd_vel_) {
      ROVER_ASSIGN_OR_RETURN(self->cmd_vel_, dds::Writer<geometry_msgs::msg::dds_::Twist_PubSubType>::Create(
                                                 participant, topics::kCmdVel));
    } else if (topic == topics::kRoverCmd.name && !self->cmd_) {
      ROVER_ASSIGN_OR_RETURN(self->cmd_, dds::Writer<rover::msg::BodyTwistCommandPubSubType>::Create(
                                             participant, topics::kRoverCmd));
    } else if (topic == topics::kEstop.name && !self->estop_) {
      ROVER_ASSIGN_OR_RETURN(self->estop_, dds::Writer<rover::msg::EmergencyStopPubSubType>::Create(
                                               participant, topics::kEstop));
    }
  }
  return Result<std::unique_ptr<DdsPublishSink>>(std::move(self));
}

Status DdsPublishSink::Publish(const std::string& topic, const PublishSample& sample) {
  bool ok = false;
  if (const auto* twist = std::get_if<geometry_msgs::msg::dds_::Twist_>(&sample)) {
    ok = topic == topics::kCmdVel.name && cmd_vel_ && cmd_vel_->Write(*twist);
  } else if (const auto* cmd = std::get_if<rover::msg::BodyTwistCommand>(&sample)) {
    ok = topic == topics::kRoverCmd.name && cmd_ && cmd_->Write(*cmd);
  } else if (const auto* estop = std::get_if<rover::msg::EmergencyStop>(&sample)) {
    ok = topic == topics::kEstop.name && estop_ && estop_->Write(*estop);
  }
  if (!ok) return Status(StatusCode::kUnavailable, "the DDS writer refused the sample");
  return Status::Ok();
}

}  // namespace rover::live
