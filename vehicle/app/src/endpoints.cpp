#include "endpoints.hpp"

#include "convert.hpp"

namespace rover::vehicle {
namespace {

// Moves a created endpoint into *out; a refusal is a runtime failure ("DDS: ...").
template <class T>
Status Take(Result<std::unique_ptr<T>> created, std::unique_ptr<T>* out, const std::string& what = "") {
  if (!created.ok()) return Status(StatusCode::kUnavailable, "DDS: " + what + created.status().message());
  *out = std::move(created).value();
  return Status::Ok();
}

}  // namespace

Result<VehicleEndpoints> VehicleEndpoints::Create(dds::Participant& participant, const VehicleConfig& config,
                                                  CommandPath& commands, int64_t stamp_ns) {
  using dds::Reader;
  using dds::SampleMeta;
  using dds::Writer;
  using geometry_msgs::msg::dds_::Twist_;
  using geometry_msgs::msg::dds_::TwistStamped_;
  VehicleEndpoints e;
  ROVER_RETURN_IF_ERROR(
      Take(Writer<msg::VehicleStatePubSubType>::Create(participant, topics::kState), &e.state));
  if (config.decimated_state_rate_hz > 0.0) {
    ROVER_RETURN_IF_ERROR(
        Take(Writer<msg::VehicleStatePubSubType>::Create(participant, topics::kStateDecimated),
             &e.state_decimated));
  }
  ROVER_RETURN_IF_ERROR(Take(
      Writer<msg::VehicleDescriptionPubSubType>::Create(participant, topics::kDescription), &e.description));
  ROVER_RETURN_IF_ERROR(
      Take(Writer<msg::DiagnosticsPubSubType>::Create(participant, topics::kDiagnostics), &e.diagnostics));
  if (config.assist.prediction_rate_hz > 0.0) {
    ROVER_RETURN_IF_ERROR(
        Take(Writer<msg::PredictionPubSubType>::Create(participant, topics::kPrediction), &e.prediction));
  }
  ROVER_RETURN_IF_ERROR(Take(Reader<msg::BodyTwistCommandPubSubType>::Create(
                                 participant, topics::kRoverCmd,
                                 [&commands](const msg::BodyTwistCommand& in, const SampleMeta&) {
                                   commands.OnCommand(FromIdl(in));
                                 }),
                             &e.command));
  if (config.cmd_vel_stamped) {
    ROVER_RETURN_IF_ERROR(
        Take(Reader<geometry_msgs::msg::dds_::TwistStamped_PubSubType>::Create(
                 participant, topics::kCmdVelStamped,
                 [&commands](const TwistStamped_& in, const SampleMeta&) { commands.OnCmdVel(FromIdl(in)); }),
             &e.cmd_vel_stamped));
  } else {
    ROVER_RETURN_IF_ERROR(
        Take(Reader<geometry_msgs::msg::dds_::Twist_PubSubType>::Create(
                 participant, topics::kCmdVel,
                 [&commands](const Twist_& in, const SampleMeta&) { commands.OnCmdVel(FromIdl(in)); }),
             &e.cmd_vel));
  }
  ROVER_RETURN_IF_ERROR(Take(Reader<msg::EmergencyStopPubSubType>::Create(
                                 participant, topics::kEstop,
                                 [&commands](const msg::EmergencyStop& in, const SampleMeta&) {
                                   commands.OnEmergencyStop(FromIdl(in));
                                 }),
                             &e.estop));
  if (config.ros.enabled) {
    ROVER_RETURN_IF_ERROR(
        Take(RosOutputs::Create(participant, config, stamp_ns), &e.ros, "(ROS 2 outputs) "));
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
