// The contract's generated type supports by DDS type name (for exact instance keys).
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "foxglove_msgsPubSubTypes.h"
#include "geometry_msgsPubSubTypes.h"
#include "rover/dds/raw_type.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::dds {

std::unique_ptr<eprosima::fastdds::dds::TopicDataType> MakeKnownTypeSupport(const std::string& type_name) {
  using Factory = std::function<std::unique_ptr<eprosima::fastdds::dds::TopicDataType>()>;
  static const std::map<std::string, Factory> kFactories = {
      {"rover::msg::BodyTwistCommand",
       [] { return std::make_unique<rover::msg::BodyTwistCommandPubSubType>(); }},
      {"rover::msg::EmergencyStop", [] { return std::make_unique<rover::msg::EmergencyStopPubSubType>(); }},
      {"rover::msg::VehicleState", [] { return std::make_unique<rover::msg::VehicleStatePubSubType>(); }},
      {"rover::msg::VehicleDescription",
       [] { return std::make_unique<rover::msg::VehicleDescriptionPubSubType>(); }},
      {"rover::msg::Diagnostics", [] { return std::make_unique<rover::msg::DiagnosticsPubSubType>(); }},
      {"rover::msg::WheelCommand", [] { return std::make_unique<rover::msg::WheelCommandPubSubType>(); }},
      {"rover::msg::SensorFrame", [] { return std::make_unique<rover::msg::SensorFramePubSubType>(); }},
      {"rover::msg::Vector3", [] { return std::make_unique<rover::msg::Vector3PubSubType>(); }},
      {"rover::msg::Quaternion", [] { return std::make_unique<rover::msg::QuaternionPubSubType>(); }},
      {"rover::msg::BodyTwist", [] { return std::make_unique<rover::msg::BodyTwistPubSubType>(); }},
      {"rover::msg::EndPodEstimate", [] { return std::make_unique<rover::msg::EndPodEstimatePubSubType>(); }},
      {"rover::msg::TractionEllipsoid",
       [] { return std::make_unique<rover::msg::TractionEllipsoidPubSubType>(); }},
      {"rover::msg::PodGeometry", [] { return std::make_unique<rover::msg::PodGeometryPubSubType>(); }},
      {"rover::msg::DiagnosticValue",
       [] { return std::make_unique<rover::msg::DiagnosticValuePubSubType>(); }},
      {"rover::msg::ImuSample", [] { return std::make_unique<rover::msg::ImuSamplePubSubType>(); }},
      {"rover::msg::SimTruth", [] { return std::make_unique<rover::msg::SimTruthPubSubType>(); }},
      {"rover::msg::TerrainProfile", [] { return std::make_unique<rover::msg::TerrainProfilePubSubType>(); }},
      {"rover::msg::Prediction", [] { return std::make_unique<rover::msg::PredictionPubSubType>(); }},
      {"rover::msg::SnapshotRequest",
       [] { return std::make_unique<rover::msg::SnapshotRequestPubSubType>(); }},
      {"rover::msg::EndPodTruth", [] { return std::make_unique<rover::msg::EndPodTruthPubSubType>(); }},
      {"geometry_msgs::msg::dds_::Vector3_",
       [] { return std::make_unique<geometry_msgs::msg::dds_::Vector3_PubSubType>(); }},
      {"geometry_msgs::msg::dds_::Twist_",
       [] { return std::make_unique<geometry_msgs::msg::dds_::Twist_PubSubType>(); }},
      {"foxglove::Time", [] { return std::make_unique<foxglove::TimePubSubType>(); }},
      {"foxglove::CompressedImage", [] { return std::make_unique<foxglove::CompressedImagePubSubType>(); }},
  };
  std::string name = type_name;
  if (name.rfind("::", 0) == 0) name.erase(0, 2);
  const auto it = kFactories.find(name);
  return it == kFactories.end() ? nullptr : it->second();
}

}  // namespace rover::dds
