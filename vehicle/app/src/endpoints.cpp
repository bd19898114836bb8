#include "endpoints.hpp"

#include "convert.hpp"

namespace rover::vehicle {
namespace {

Status DdsError(const std::string& error) { return Status(StatusCode::kUnavailable, "DDS: " + error); }

}  // namespace

Result<VehicleEndpoints> VehicleEndpoints::Create(dds::Participant& participant, const VehicleConfig& config,
                                                  CommandPath& commands, int64_t stamp_ns) {
  using dds::Reader;
  using dds::SampleMeta;
  using dds::Writer;
  using geometry_msgs::msg::dds_::Twist_;
  using geometry_msgs::msg::dds_::TwistStamped_;
  std::string error;
  VehicleEndpoints e;
  e.state = Writer<msg::VehicleStatePubSubType>::Create(participant, topics::kState, &error);
  e.description =
      Writer<msg::VehicleDescriptionPubSubType>::Create(participant, topics::kDescription, &error);
  e.diagnostics = Writer<msg::DiagnosticsPubSubType>::Create(participant, topics::kDiagnostics, &error);
  if (!e.state || !e.description || !e.diagnostics) return DdsError(error);
  e.command = Reader<msg::BodyTwistCommandPubSubType>::Create(
      participant, topics::kRoverCmd,
      [&commands](const msg::BodyTwistCommand& in, const SampleMeta&) { commands.OnCommand(FromIdl(in)); },
      &error);
  if (config.cmd_vel_stamped) {
    e.cmd_vel_stamped = Reader<geometry_msgs::msg::dds_::TwistStamped_PubSubType>::Create(
        participant, topics::kCmdVelStamped,
        [&commands](const TwistStamped_& in, const SampleMeta&) { commands.OnCmdVel(FromIdl(in)); }, &error);
  } else {
    e.cmd_vel = Reader<geometry_msgs::msg::dds_::Twist_PubSubType>::Create(
        participant, topics::kCmdVel,
        [&commands](const Twist_& in, const SampleMeta&) { commands.OnCmdVel(FromIdl(in)); }, &error);
  }
  e.estop = Reader<msg::EmergencyStopPubSubType>::Create(
      participant, topics::kEstop,
      [&commands](const msg::EmergencyStop& in, const SampleMeta&) { commands.OnEmergencyStop(FromIdl(in)); },
      &error);
  if (!e.command || (!e.cmd_vel && !e.cmd_vel_stamped) || !e.estop) return DdsError(error);
  if (config.ros.enabled) {
    e.ros = RosOutputs::Create(participant, config, stamp_ns, &error);
    if (!e.ros) return DdsError("(ROS 2 outputs) " + error);
  }
  return Result<VehicleEndpoints>(std::move(e));
}

void VehicleEndpoints::PublishDescription(const VehicleConfig& config, const std::vector<double>& terrain_x_m,
                                          const std::vector<double>& terrain_z_m, int64_t stamp_ns) {
  msg::VehicleDescription message;
  ToIdl(config, terrain_x_m, terrain_z_m, stamp_ns, &message);
  description->Write(message);
}

}  // namespace rover::vehicle
