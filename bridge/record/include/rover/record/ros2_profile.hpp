#pragma once
// The MCAP `ros2` profile as rosbag2's MCAP storage plugin writes it, for the
// contract's DDS types: ROS topic names ("/rover/state" for the DDS topic
// "rt/rover/state"), ROS type names ("rover_msgs/msg/VehicleState",
// "geometry_msgs/msg/Twist" for "geometry_msgs::msg::dds_::Twist_"), `ros2idl`
// schemas (the type's IDL, then each type it uses after a separator line and
// "IDL: <type>"), and the channel metadata `offered_qos_profiles` in rosbag2's YAML.
// The CDR payloads are the same bytes in both profiles. Pure, no DDS. Design notes:
// docs/MCAP.md.
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "rover/common/status.hpp"
#include "rover/record/qos_metadata.hpp"

namespace rover::record {

/// The MCAP header profile of ROS 2 recordings.
inline constexpr std::string_view kRos2Profile = "ros2";
/// Channel metadata key of the publishers' QoS (a YAML list, as rosbag2 writes it).
inline constexpr std::string_view kOfferedQosKey = "offered_qos_profiles";

/// "rt/rover/state" -> "/rover/state"; a name without the ROS prefix gets a leading '/'.
[[nodiscard]] std::string Ros2TopicName(std::string_view dds_topic);
/// "/rover/state" -> "rt/rover/state" (the DDS topic ROS 2 publishes /rover/state on).
[[nodiscard]] std::string DdsTopicName(std::string_view ros2_topic);

/// The ROS type name of a DDS type name. ROS 2's mangling is undone, the package being
/// the type's first module ("tf2_msgs::msg::dds_::TFMessage_" -> "tf2_msgs/msg/TFMessage",
/// whichever IDL file defines it); roverlink's own contract types take their package from
/// the IDL file that defines them ("rover::msg::VehicleState" -> "rover_msgs/msg/VehicleState",
/// "foxglove::SceneUpdate" -> "foxglove_msgs/msg/SceneUpdate").
[[nodiscard]] std::string Ros2TypeName(std::string_view dds_type);
/// The DDS type name of a ROS type name: the contract's type if it defines one, else
/// ROS 2's mangling ("pkg/msg/T" -> "pkg::msg::dds_::T_"); nullopt if not "pkg/msg/T".
[[nodiscard]] std::optional<std::string> DdsTypeName(std::string_view ros2_type);

/// The `ros2idl` schema text of a contract type (nullopt for a type it does not define):
/// the type's definition in ROS naming, then every type it depends on.
[[nodiscard]] std::optional<std::string> Ros2IdlSchema(std::string_view dds_type);

/// offered_qos_profiles for one discovered publisher, in rosbag2's YAML (the numeric
/// enum form every rosbag2 release reads): history unknown (3) with depth 0, as rosbag2
/// records publishers whose history discovery does not reveal; infinite durations.
[[nodiscard]] std::string OfferedQosProfilesYaml(const TopicQos& qos);
/// Reliability and durability of the first profile of an offered_qos_profiles value,
/// numeric or named ("reliable", "transient_local", ...); a kParseError naming the
/// field and its value when it cannot be read.
[[nodiscard]] Result<TopicQos> ParseOfferedQosProfiles(std::string_view yaml);

/// The QoS a channel was recorded with, whichever profile wrote it: from
/// offered_qos_profiles when the metadata has it, else from the DDS profile's keys
/// (FromMetadata). Errors name the topic.
[[nodiscard]] Result<TopicQos> RecordedQos(const std::string& topic,
                                           const std::map<std::string, std::string>& metadata);

}  // namespace rover::record
