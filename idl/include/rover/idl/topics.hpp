#pragma once
// Topic names, type names and QoS of the whole stack, in one place. Every process
// (vehicle, operator, bridge, tests) takes its endpoints from here, so a name or a
// QoS change is one edit. Pure data: no DDS headers (rover::dds turns a QosSpec
// into Fast DDS QoS).
//
// Names follow ROS 2's mapping: a ROS topic /rover/state is the DDS topic
// "rt/rover/state", so `ros2 topic echo /rover/state` finds it (with the type
// support installed) and other vendors interoperate.
#include <array>
#include <string_view>

namespace rover::topics {

enum class Reliability { kReliable, kBestEffort };
enum class Durability { kVolatile, kTransientLocal };

struct QosSpec {
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  int history_depth = 1;    ///< KEEP_LAST depth (per instance for keyed topics)
  double deadline_s = 0.0;  ///< 0 = no deadline QoS
};

struct TopicSpec {
  std::string_view name;       ///< DDS topic name ("rt/...")
  std::string_view type_name;  ///< DDS type name: the IDL's scoped name, no leading "::"
  QosSpec qos;
};

// The operator's commands (ROS 2 standard twist): any rate, reliable, keep last 10.
inline constexpr TopicSpec kCmdVel{"rt/cmd_vel",
                                   "geometry_msgs::msg::dds_::Twist_",
                                   {Reliability::kReliable, Durability::kVolatile, 10, 0.0}};
// roverlink's own command: 50 Hz, latest wins. The deadline (0.1 s, five periods at
// 50 Hz) lets both sides see a missed command stream in DDS status too; the
// vehicle's own watchdog is what stops it.
inline constexpr TopicSpec kRoverCmd{
    "rt/rover/cmd", "rover::msg::BodyTwistCommand", {Reliability::kReliable, Durability::kVolatile, 1, 0.1}};
// Emergency stop: transient local so a late-joining vehicle sees a latched e-stop.
inline constexpr TopicSpec kEstop{"rt/rover/estop",
                                  "rover::msg::EmergencyStop",
                                  {Reliability::kReliable, Durability::kTransientLocal, 1, 0.0}};
// Vehicle state at 50 Hz: best effort, only the newest sample matters.
inline constexpr TopicSpec kState{
    "rt/rover/state", "rover::msg::VehicleState", {Reliability::kBestEffort, Durability::kVolatile, 1, 0.0}};
// Geometry and limits, published once: transient local for late joiners.
inline constexpr TopicSpec kDescription{"rt/rover/description",
                                        "rover::msg::VehicleDescription",
                                        {Reliability::kReliable, Durability::kTransientLocal, 1, 0.0}};
inline constexpr TopicSpec kDiagnostics{"rt/rover/diagnostics",
                                        "rover::msg::Diagnostics",
                                        {Reliability::kReliable, Durability::kVolatile, 10, 0.0}};
// Plant interface for real drivers: wheel setpoints at the loop rate (latest wins)
// and sensor frames (200 Hz; the estimator wants every frame, so keep a few).
inline constexpr TopicSpec kWheelCmd{"rt/rover/wheel_cmd",
                                     "rover::msg::WheelCommand",
                                     {Reliability::kBestEffort, Durability::kVolatile, 1, 0.0}};
inline constexpr TopicSpec kSensors{
    "rt/rover/sensors", "rover::msg::SensorFrame", {Reliability::kReliable, Durability::kVolatile, 8, 0.0}};
// The operator's dashboard as JPEG frames, in Foxglove's CompressedImage layout.
inline constexpr TopicSpec kDashboardImage{"rt/rover/dashboard/compressed",
                                           "foxglove::CompressedImage",
                                           {Reliability::kBestEffort, Durability::kVolatile, 1, 0.0}};

// The simulator's ground truth (rover::msg::SimTruth), one sample per VehicleState
// and only with the built-in simulator: it is the reference that estimate-vs-truth
// plots and recorded gamma errors are computed from, so unlike the state it is
// reliable (the recorder matches it reliably, KEEP_ALL) with a 1 s history at 50 Hz
// (50 samples per vehicle), so a reader that stalls briefly loses nothing; volatile:
// a late joiner needs no old truth.
inline constexpr TopicSpec kSimTruth{
    "rt/rover/sim/truth", "rover::msg::SimTruth", {Reliability::kReliable, Durability::kVolatile, 50, 0.0}};

inline constexpr std::array<TopicSpec, 10> kAllTopics{kCmdVel,         kRoverCmd,    kEstop,    kState,
                                                      kDescription,    kDiagnostics, kWheelCmd, kSensors,
                                                      kDashboardImage, kSimTruth};

// The 3D scene of the rover in Foxglove's own schemas, published by rover-bridge's
// scene publisher (bridge/scene, docs/LIVE.md): frame transforms at the state rate
// (newest wins), scene entities at a lower rate (reliable: a panel must not miss the
// entity that replaces the last one).
inline constexpr TopicSpec kSceneTransforms{"rt/rover/scene/transforms",
                                            "foxglove::FrameTransforms",
                                            {Reliability::kBestEffort, Durability::kVolatile, 1, 0.0}};
inline constexpr TopicSpec kSceneUpdate{"rt/rover/scene/update",
                                        "foxglove::SceneUpdate",
                                        {Reliability::kReliable, Durability::kVolatile, 1, 0.0}};
// rover-bridge live's own health at 1 Hz (clients, per-client sends and drops).
inline constexpr TopicSpec kLiveStatus{"rt/rover/bridge/live",
                                       "rover::msg::Diagnostics",
                                       {Reliability::kReliable, Durability::kVolatile, 10, 0.0}};
// The live server's topics (kept apart from kAllTopics, which the vehicle stack owns).
inline constexpr std::array<TopicSpec, 3> kLiveTopics{kSceneTransforms, kSceneUpdate, kLiveStatus};

// ROS 2 standard outputs of the vehicle (docs/ROS2.md), written by its state thread.
// rt/cmd_vel as geometry_msgs/msg/TwistStamped when the vehicle runs with
// cmd_vel.stamped = true (same topic name, the other ROS 2 type, same QoS).
inline constexpr TopicSpec kCmdVelStamped{"rt/cmd_vel",
                                          "geometry_msgs::msg::dds_::TwistStamped_",
                                          {Reliability::kReliable, Durability::kVolatile, 10, 0.0}};
// QoS as ROS 2's defaults for these topics: reliable keep-last sensor-style streams,
// transient local for what a late joiner needs once (tf_static, robot_description).
inline constexpr TopicSpec kOdom{
    "rt/odom", "nav_msgs::msg::dds_::Odometry_", {Reliability::kReliable, Durability::kVolatile, 10, 0.0}};
inline constexpr TopicSpec kTf{
    "rt/tf", "tf2_msgs::msg::dds_::TFMessage_", {Reliability::kReliable, Durability::kVolatile, 100, 0.0}};
inline constexpr TopicSpec kTfStatic{"rt/tf_static",
                                     "tf2_msgs::msg::dds_::TFMessage_",
                                     {Reliability::kReliable, Durability::kTransientLocal, 1, 0.0}};
inline constexpr TopicSpec kJointStates{"rt/joint_states",
                                        "sensor_msgs::msg::dds_::JointState_",
                                        {Reliability::kReliable, Durability::kVolatile, 10, 0.0}};
inline constexpr TopicSpec kRosDiagnostics{"rt/diagnostics",
                                           "diagnostic_msgs::msg::dds_::DiagnosticArray_",
                                           {Reliability::kReliable, Durability::kVolatile, 10, 0.0}};
inline constexpr TopicSpec kRobotDescription{"rt/robot_description",
                                             "std_msgs::msg::dds_::String_",
                                             {Reliability::kReliable, Durability::kTransientLocal, 1, 0.0}};
inline constexpr std::array<TopicSpec, 7> kRos2Topics{
    kCmdVelStamped, kOdom, kTf, kTfStatic, kJointStates, kRosDiagnostics, kRobotDescription};

/// The ROS 2 topic name of a DDS topic name ("rt/rover/state" -> "/rover/state").
constexpr std::string_view RosName(std::string_view dds_name) {
  return dds_name.substr(0, 3) == "rt/" ? dds_name.substr(2) : dds_name;
}

}  // namespace rover::topics
