#pragma once
// The vehicle's DDS endpoints in one bundle (docs/VEHICLE.md): the command, cmd_vel
// and e-stop readers, which hand every sample to the CommandPath, and the state,
// description, diagnostics and ROS 2 writers the state publisher uses.
#include <memory>
#include <vector>

#include "rover/vehicle/loop.hpp"
#include "ros_outputs.hpp"
#include "rover/common/status.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/vehicle/config.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::vehicle {

struct VehicleEndpoints {
  std::unique_ptr<dds::Writer<msg::VehicleStatePubSubType>> state;
  /// rt/rover/state/decimated; nullptr with `decimated_state_rate_hz = 0`.
  std::unique_ptr<dds::Writer<msg::VehicleStatePubSubType>> state_decimated;
  std::unique_ptr<dds::Writer<msg::VehicleDescriptionPubSubType>> description;
  std::unique_ptr<dds::Writer<msg::DiagnosticsPubSubType>> diagnostics;
  /// rt/rover/prediction; nullptr with `assist.prediction_rate_hz = 0`.
  std::unique_ptr<dds::Writer<msg::PredictionPubSubType>> prediction;
  std::unique_ptr<RosOutputs> ros;  ///< nullptr with `ros.enabled = false`
  std::unique_ptr<dds::Reader<msg::BodyTwistCommandPubSubType>> command;
  /// One of the two, as `cmd_vel_stamped` says (one type per topic).
  std::unique_ptr<dds::Reader<geometry_msgs::msg::dds_::Twist_PubSubType>> cmd_vel;
  std::unique_ptr<dds::Reader<geometry_msgs::msg::dds_::TwistStamped_PubSubType>> cmd_vel_stamped;
  std::unique_ptr<dds::Reader<msg::EmergencyStopPubSubType>> estop;

  /// The readers call `commands` from the DDS listener threads from the moment they
  /// exist: it must outlive the bundle. kUnavailable naming what failed.
  static Result<VehicleEndpoints> Create(dds::Participant& participant, const VehicleConfig& config,
                                         CommandPath& commands, int64_t stamp_ns);

  /// rt/rover/description (transient local): once, at start.
  void PublishDescription(const VehicleConfig& config, const std::vector<double>& terrain_x_m,
                          const std::vector<double>& terrain_z_m, int64_t stamp_ns);
};

}  // namespace rover::vehicle
