#include "rover/record/ros2_profile.hpp"

#include <gtest/gtest.h>

#include <map>

#include "rover/idl/schemas.hpp"

namespace rover::record {
namespace {
using topics::Durability;
using topics::Reliability;

TEST(Ros2Profile, TopicNamesFollowRos2sMapping) {
  EXPECT_EQ(Ros2TopicName("rt/rover/state"), "/rover/state");
  EXPECT_EQ(Ros2TopicName("rt/cmd_vel"), "/cmd_vel");
  EXPECT_EQ(Ros2TopicName("plain_dds_topic"), "/plain_dds_topic");
  EXPECT_EQ(DdsTopicName("/rover/state"), "rt/rover/state");
  EXPECT_EQ(DdsTopicName("/cmd_vel"), "rt/cmd_vel");
}

TEST(Ros2Profile, RoverTypeNamesTakeThePackageOfTheirIdlFileAndRos2OnesUndoTheMangling) {
  EXPECT_EQ(Ros2TypeName("rover::msg::VehicleState"), "rover_msgs/msg/VehicleState");
  EXPECT_EQ(Ros2TypeName("::rover::msg::VehicleDescription"), "rover_msgs/msg/VehicleDescription");
  EXPECT_EQ(Ros2TypeName("geometry_msgs::msg::dds_::Twist_"), "geometry_msgs/msg/Twist");
  EXPECT_EQ(Ros2TypeName("sensor_msgs::msg::dds_::Imu_"), "sensor_msgs/msg/Imu");  // not in the contract
  // Back: every contract type maps to itself; an unknown ROS type to ROS 2's mangling.
  for (const std::string& t : idl::KnownTypeNames())
    EXPECT_EQ(DdsTypeName(Ros2TypeName(t)).value_or(""), t) << t;
  EXPECT_EQ(DdsTypeName("sensor_msgs/msg/Imu").value_or(""), "sensor_msgs::msg::dds_::Imu_");
  EXPECT_FALSE(DdsTypeName("rover::msg::VehicleState").has_value());
  EXPECT_FALSE(DdsTypeName("pkg/srv/Thing").has_value());
}

TEST(Ros2Profile, Ros2StandardTypesTakeThePackageOfTheirModulesNotOfTheirIdlFile) {
  // ros2_msgs.idl holds several ROS 2 packages: each type is named by its own modules,
  // as ROS 2 tools and Foxglove look them up (tf2_msgs/msg/TFMessage for the 3D panel).
  const std::map<std::string, std::string> expected = {
      {"tf2_msgs::msg::dds_::TFMessage_", "tf2_msgs/msg/TFMessage"},
      {"nav_msgs::msg::dds_::Odometry_", "nav_msgs/msg/Odometry"},
      {"sensor_msgs::msg::dds_::JointState_", "sensor_msgs/msg/JointState"},
      {"diagnostic_msgs::msg::dds_::DiagnosticArray_", "diagnostic_msgs/msg/DiagnosticArray"},
      {"diagnostic_msgs::msg::dds_::DiagnosticStatus_", "diagnostic_msgs/msg/DiagnosticStatus"},
      {"diagnostic_msgs::msg::dds_::KeyValue_", "diagnostic_msgs/msg/KeyValue"},
      {"std_msgs::msg::dds_::String_", "std_msgs/msg/String"},
      {"std_msgs::msg::dds_::Header_", "std_msgs/msg/Header"},
      {"builtin_interfaces::msg::dds_::Time_", "builtin_interfaces/msg/Time"},
      {"geometry_msgs::msg::dds_::TransformStamped_", "geometry_msgs/msg/TransformStamped"},
      {"geometry_msgs::msg::dds_::TwistStamped_", "geometry_msgs/msg/TwistStamped"},
      {"geometry_msgs::msg::dds_::PoseWithCovariance_", "geometry_msgs/msg/PoseWithCovariance"},
      {"geometry_msgs::msg::dds_::Vector3_", "geometry_msgs/msg/Vector3"},
      {"foxglove::FrameTransforms", "foxglove_msgs/msg/FrameTransforms"},
      {"foxglove::SceneUpdate", "foxglove_msgs/msg/SceneUpdate"},
      {"rover::msg::SimTruth", "rover_msgs/msg/SimTruth"},
  };
  for (const auto& [dds, ros] : expected) {
    EXPECT_EQ(Ros2TypeName(dds), ros) << dds;
    EXPECT_EQ(DdsTypeName(ros).value_or(""), dds) << ros;
  }
  // Every mangled type of the contract: "pkg::msg::dds_::T_" <-> "pkg/msg/T".
  int mangled = 0;
  for (const std::string& t : idl::KnownTypeNames()) {
    const std::size_t at = t.find("::msg::dds_::");
    if (at == std::string::npos) continue;
    ++mangled;
    const std::string leaf = t.substr(at + 13);
    EXPECT_EQ(Ros2TypeName(t), t.substr(0, at) + "/msg/" + leaf.substr(0, leaf.size() - 1)) << t;
  }
  EXPECT_GE(mangled, 19);  // ros2_msgs.idl and geometry_msgs.idl
  // The dependencies inside a schema carry the same names.
  const auto odom = Ros2IdlSchema("nav_msgs::msg::dds_::Odometry_");
  ASSERT_TRUE(odom.has_value());
  EXPECT_EQ(
      odom->rfind(
          "module nav_msgs {\n  module msg {\n    struct Odometry {\n      std_msgs::msg::Header header;", 0),
      0u)
      << *odom;
  for (const char* dep : {"std_msgs/msg/Header", "builtin_interfaces/msg/Time",
                          "geometry_msgs/msg/PoseWithCovariance", "geometry_msgs/msg/TwistWithCovariance"}) {
    EXPECT_NE(odom->find("\nIDL: " + std::string(dep) + "\n"), std::string::npos) << dep;
  }
  EXPECT_EQ(odom->find("ros2_msgs"), std::string::npos) << *odom;
}

TEST(Ros2Profile, Ros2idlSchemaHoldsTheTypeThenEachDependencyOnceInRosNaming) {
  const auto twist = Ros2IdlSchema("geometry_msgs::msg::dds_::Twist_");
  ASSERT_TRUE(twist.has_value());
  EXPECT_EQ(
      *twist,
      "module geometry_msgs {\n  module msg {\n    struct Twist {\n"
      "      geometry_msgs::msg::Vector3 linear;\n      geometry_msgs::msg::Vector3 angular;\n"
      "    };\n  };\n};\n\n" +
          std::string(80, '=') +
          "\nIDL: geometry_msgs/msg/Vector3\nmodule geometry_msgs {\n  module msg {\n    struct Vector3 {\n"
          "      double x;\n      double y;\n      double z;\n    };\n  };\n};\n");
  const auto state = Ros2IdlSchema("rover::msg::VehicleState");
  ASSERT_TRUE(state.has_value());
  EXPECT_EQ(state->rfind("module rover_msgs {\n  module msg {\n    struct VehicleState {\n", 0), 0u);
  for (const char* dep :
       {"VehicleMode", "BodyTwist", "Vector3", "EndPodEstimate", "TractionEllipsoid", "Quaternion"}) {
    const std::string header = "\nIDL: rover_msgs/msg/" + std::string(dep) + "\n";
    const std::size_t at = state->find(header);
    EXPECT_NE(at, std::string::npos) << dep;
    EXPECT_EQ(state->find(header, at + 1), std::string::npos) << dep << " twice";
  }
  EXPECT_EQ(state->find("rover::"), std::string::npos);  // no DDS scoped name is left
  EXPECT_EQ(state->find("//"), std::string::npos);
  EXPECT_FALSE(Ros2IdlSchema("rover::msg::VehicleMode").has_value());  // an enum, not a message
  EXPECT_FALSE(Ros2IdlSchema("sensor_msgs::msg::dds_::Imu_").has_value());
}

TEST(Ros2Profile, OfferedQosProfilesRoundTripAndAcceptNamedValues) {
  for (const Reliability r : {Reliability::kReliable, Reliability::kBestEffort}) {
    for (const Durability d : {Durability::kVolatile, Durability::kTransientLocal}) {
      const std::string yaml = OfferedQosProfilesYaml({r, d});
      EXPECT_EQ(yaml.rfind("- history: 3\n  depth: 0\n  reliability: ", 0), 0u) << yaml;
      const auto back = ParseOfferedQosProfiles(yaml);
      ASSERT_TRUE(back.ok()) << back.status().ToString();
      EXPECT_EQ(back->reliability, r);
      EXPECT_EQ(back->durability, d);
    }
  }
  const auto named = ParseOfferedQosProfiles(
      "- history: unknown\n  depth: 0\n  reliability: best_effort\n  durability: transient_local\n"
      "- history: unknown\n  reliability: reliable\n  durability: volatile\n");
  ASSERT_TRUE(named.ok()) << named.status().ToString();
  EXPECT_EQ(named->reliability, Reliability::kBestEffort);  // the first publisher's
  EXPECT_EQ(named->durability, Durability::kTransientLocal);
}

TEST(Ros2Profile, UnreadableOfferedQosProfilesNameTheFieldAndValue) {
  const auto bad_reliability = ParseOfferedQosProfiles("- reliability: 7\n  durability: 1\n");
  ASSERT_FALSE(bad_reliability.ok());
  EXPECT_EQ(bad_reliability.status().code(), rover::StatusCode::kParseError);
  EXPECT_EQ(bad_reliability.status().message(), "unknown reliability '7' in offered_qos_profiles");
  const auto bad_durability = ParseOfferedQosProfiles("- reliability: 1\n  durability: forever\n");
  ASSERT_FALSE(bad_durability.ok());
  EXPECT_EQ(bad_durability.status().message(), "unknown durability 'forever' in offered_qos_profiles");
  const auto missing = ParseOfferedQosProfiles("nothing");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), rover::StatusCode::kParseError);
  EXPECT_EQ(missing.status().message(), "offered_qos_profiles has no reliability or durability");
}

}  // namespace
}  // namespace rover::record
