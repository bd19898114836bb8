#pragma once
// Topic names, type names and QoS of the whole stack, in one place. Every process
// (vehicle, operator, bridge, tests) takes its endpoints from here, so a name or a
// QoS change is one edit. Pure data: no DDS headers (rover::dds turns a QosSpec
// into Fast DDS QoS).
//
// Names follow ROS 2's mapping: a ROS topic /rover/state is the DDS topic
// "rt/rover/state", so `ros2 topic echo /rover/state` finds it (with the type
// support installed) and other vendors interoperate.
//
// One table, kTopics, one row per topic (name, type, QoS, group, id); the named
// constants (kState, ...) are its rows. A topic is added as an id and a row: the
// static_asserts below fail to compile when the two disagree.
#include <array>
#include <cstddef>
#include <string_view>

namespace rover::topics {

// The QoS vocabulary of the whole stack, the one enum set for it: the rows below, the
// bridge's recorded channel metadata and discovered writers all use it, and rover::dds
// (rover/dds/qos.hpp) maps it to and from Fast DDS's policy kinds.
enum class Reliability { kReliable, kBestEffort };
/// The stack's own topics are volatile or transient local; transient and persistent
/// exist because other writers may offer them (the recorder discovers and records
/// them, the player reads them back).
enum class Durability { kVolatile, kTransientLocal, kTransient, kPersistent };

struct QosSpec {
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  int history_depth = 1;    ///< KEEP_LAST depth (per instance for keyed topics)
  double deadline_s = 0.0;  ///< 0 = no deadline QoS
  /// Reliable writers: the heartbeat period, how soon a reader learns of a sample it
  /// missed (and acknowledges, which a flush at shutdown waits for); 0 = Fast DDS's
  /// default (3 s).
  double heartbeat_period_s = 0.0;
};

/// Who owns a topic.
enum class TopicGroup {
  kStack,  ///< roverlink's own stack: vehicle, operator, drivers, simulator
  kLive,   ///< rover-bridge's own (the 3D scene, the live server's health, snapshot requests)
  kRos2,   ///< the vehicle's ROS 2 standard outputs (docs/ROS2.md)
  kOther,  ///< not in the table (a test's own topic)
};

/// Every topic, in the order of the table's rows.
enum class TopicId {
  kCmdVel,
  kRoverCmd,
  kEstop,
  kState,
  kStateDecimated,
  kDescription,
  kDiagnostics,
  kWheelCmd,
  kSensors,
  kDashboardImage,
  kSimTruth,
  kSimTerrain,
  kPrediction,
  kSceneTransforms,
  kSceneUpdate,
  kLiveStatus,
  kSnapshotRequest,
  kCmdVelStamped,
  kOdom,
  kTf,
  kTfStatic,
  kJointStates,
  kRosDiagnostics,
  kRobotDescription,
  kCount,
};

struct TopicSpec {
  std::string_view name;       ///< DDS topic name ("rt/...")
  std::string_view type_name;  ///< DDS type name: the IDL's scoped name, no leading "::"
  QosSpec qos;
  TopicGroup group = TopicGroup::kOther;
  TopicId id = TopicId::kCount;  ///< kCount: not a row of kTopics (a test's own topic)
};

inline constexpr std::array<TopicSpec, static_cast<std::size_t>(TopicId::kCount)> kTopics{{
    // The operator's commands (ROS 2 standard twist): any rate, reliable, keep last 10.
    {"rt/cmd_vel",
     "geometry_msgs::msg::dds_::Twist_",
     {Reliability::kReliable, Durability::kVolatile, 10, 0.0},
     TopicGroup::kStack,
     TopicId::kCmdVel},
    // roverlink's own command: 50 Hz, latest wins. The deadline (0.1 s, five periods at
    // 50 Hz) lets both sides see a missed command stream in DDS status too; the
    // vehicle's own watchdog is what stops it.
    {"rt/rover/cmd",
     "rover::msg::BodyTwistCommand",
     {Reliability::kReliable, Durability::kVolatile, 1, 0.1},
     TopicGroup::kStack,
     TopicId::kRoverCmd},
    // Emergency stop: transient local so a late-joining vehicle sees a latched e-stop.
    {"rt/rover/estop",
     "rover::msg::EmergencyStop",
     {Reliability::kReliable, Durability::kTransientLocal, 1, 0.0},
     TopicGroup::kStack,
     TopicId::kEstop},
    // Vehicle state at 50 Hz: best effort, only the newest sample matters.
    {"rt/rover/state",
     "rover::msg::VehicleState",
     {Reliability::kBestEffort, Durability::kVolatile, 1, 0.0},
     TopicGroup::kStack,
     TopicId::kState},
    // The same states decimated to `loop.decimated_state_rate_hz` (10 Hz): every Nth
    // state, its seq unchanged (so its gaps are by design), for operators behind a
    // slow link (docs/DEPLOYMENT.md "Teleop over a radio link").
    {"rt/rover/state/decimated",
     "rover::msg::VehicleState",
     {Reliability::kBestEffort, Durability::kVolatile, 1, 0.0},
     TopicGroup::kStack,
     TopicId::kStateDecimated},
    // Geometry and limits, published once: transient local for late joiners.
    {"rt/rover/description",
     "rover::msg::VehicleDescription",
     {Reliability::kReliable, Durability::kTransientLocal, 1, 0.0},
     TopicGroup::kStack,
     TopicId::kDescription},
    {"rt/rover/diagnostics",
     "rover::msg::Diagnostics",
     {Reliability::kReliable, Durability::kVolatile, 10, 0.0},
     TopicGroup::kStack,
     TopicId::kDiagnostics},
    // Plant interface for real drivers: wheel setpoints at the loop rate (latest wins)
    // and sensor frames (200 Hz; the estimator wants every frame, so keep a few).
    {"rt/rover/wheel_cmd",
     "rover::msg::WheelCommand",
     {Reliability::kBestEffort, Durability::kVolatile, 1, 0.0},
     TopicGroup::kStack,
     TopicId::kWheelCmd},
    {"rt/rover/sensors",
     "rover::msg::SensorFrame",
     {Reliability::kReliable, Durability::kVolatile, 8, 0.0},
     TopicGroup::kStack,
     TopicId::kSensors},
    // The operator's dashboard as JPEG frames, in Foxglove's CompressedImage layout.
    {"rt/rover/dashboard/compressed",
     "foxglove::CompressedImage",
     {Reliability::kBestEffort, Durability::kVolatile, 1, 0.0},
     TopicGroup::kStack,
     TopicId::kDashboardImage},
    // The simulator's ground truth (rover::msg::SimTruth), one sample per sensor frame
    // (rover-sim) or per VehicleState (the in-process simulator), keyed by the sensor
    // frame's seq, which the state names as sensor_seq: the reference that
    // estimate-vs-truth plots and recorded gamma errors are computed from, so unlike the
    // state it is reliable (the recorder matches it reliably, KEEP_ALL) with a 1 s
    // history at the 200 Hz frame rate, so a reader that stalls briefly loses nothing;
    // volatile: a late joiner needs no old truth. Heartbeats every 0.1 s: a lost sample
    // is repaired within 0.1 s, and the flush of the last truths at shutdown (the writer
    // waits for the readers' acknowledgments) takes about that long instead of Fast
    // DDS's 3 s.
    {"rt/rover/sim/truth",
     "rover::msg::SimTruth",
     {Reliability::kReliable, Durability::kVolatile, 200, 0.0, 0.1},
     TopicGroup::kStack,
     TopicId::kSimTruth},
    // The simulated course's profile for display (rover-sim, once): transient local for
    // late joiners, as the description.
    {"rt/rover/sim/terrain",
     "rover::msg::TerrainProfile",
     {Reliability::kReliable, Durability::kTransientLocal, 1, 0.0},
     TopicGroup::kStack,
     TopicId::kSimTerrain},
    // The vehicle's margin prediction (docs/ASSIST.md) at 5 Hz: best effort, only the
    // newest matters (31 configurations each: an operator behind a radio does without
    // it, docs/DEPLOYMENT.md).
    {"rt/rover/prediction",
     "rover::msg::Prediction",
     {Reliability::kBestEffort, Durability::kVolatile, 1, 0.0},
     TopicGroup::kStack,
     TopicId::kPrediction},

    // The 3D scene of the rover in Foxglove's own schemas, published by rover-bridge's
    // scene publisher (live::ScenePublisher over bridge/scene, docs/LIVE.md): frame
    // transforms at the state rate (newest wins), scene entities at a lower rate
    // (reliable: a panel must not miss the entity that replaces the last one).
    {"rt/rover/scene/transforms",
     "foxglove::FrameTransforms",
     {Reliability::kBestEffort, Durability::kVolatile, 1, 0.0},
     TopicGroup::kLive,
     TopicId::kSceneTransforms},
    {"rt/rover/scene/update",
     "foxglove::SceneUpdate",
     {Reliability::kReliable, Durability::kVolatile, 1, 0.0},
     TopicGroup::kLive,
     TopicId::kSceneUpdate},
    // rover-bridge live's own health at 1 Hz (clients, per-client sends and drops).
    {"rt/rover/bridge/live",
     "rover::msg::Diagnostics",
     {Reliability::kReliable, Durability::kVolatile, 10, 0.0},
     TopicGroup::kLive,
     TopicId::kLiveStatus},
    // Snapshot requests to the recorders in snapshot mode (rover-bridge snapshot):
    // reliable, so a request reaches every matched recorder; volatile, so a recorder
    // that starts later never writes for an old one.
    {"rt/rover/bridge/snapshot",
     "rover::msg::SnapshotRequest",
     {Reliability::kReliable, Durability::kVolatile, 10, 0.0},
     TopicGroup::kLive,
     TopicId::kSnapshotRequest},

    // ROS 2 standard outputs of the vehicle (docs/ROS2.md), written by its state thread.
    // rt/cmd_vel as geometry_msgs/msg/TwistStamped when the vehicle runs with
    // cmd_vel.stamped = true (same topic name, the other ROS 2 type, same QoS).
    {"rt/cmd_vel",
     "geometry_msgs::msg::dds_::TwistStamped_",
     {Reliability::kReliable, Durability::kVolatile, 10, 0.0},
     TopicGroup::kRos2,
     TopicId::kCmdVelStamped},
    // QoS as ROS 2's defaults for these topics: reliable keep-last sensor-style streams,
    // transient local for what a late joiner needs once (tf_static, robot_description).
    {"rt/odom",
     "nav_msgs::msg::dds_::Odometry_",
     {Reliability::kReliable, Durability::kVolatile, 10, 0.0},
     TopicGroup::kRos2,
     TopicId::kOdom},
    {"rt/tf",
     "tf2_msgs::msg::dds_::TFMessage_",
     {Reliability::kReliable, Durability::kVolatile, 100, 0.0},
     TopicGroup::kRos2,
     TopicId::kTf},
    {"rt/tf_static",
     "tf2_msgs::msg::dds_::TFMessage_",
     {Reliability::kReliable, Durability::kTransientLocal, 1, 0.0},
     TopicGroup::kRos2,
     TopicId::kTfStatic},
    {"rt/joint_states",
     "sensor_msgs::msg::dds_::JointState_",
     {Reliability::kReliable, Durability::kVolatile, 10, 0.0},
     TopicGroup::kRos2,
     TopicId::kJointStates},
    {"rt/diagnostics",
     "diagnostic_msgs::msg::dds_::DiagnosticArray_",
     {Reliability::kReliable, Durability::kVolatile, 10, 0.0},
     TopicGroup::kRos2,
     TopicId::kRosDiagnostics},
    {"rt/robot_description",
     "std_msgs::msg::dds_::String_",
     {Reliability::kReliable, Durability::kTransientLocal, 1, 0.0},
     TopicGroup::kRos2,
     TopicId::kRobotDescription},
}};

/// The row of a topic.
constexpr const TopicSpec& Topic(TopicId id) { return kTopics[static_cast<std::size_t>(id)]; }

namespace detail {
constexpr bool RowsAreInIdOrder() {
  for (std::size_t i = 0; i < kTopics.size(); ++i) {
    if (static_cast<std::size_t>(kTopics[i].id) != i) return false;
  }
  return true;
}
constexpr bool RowsAreWellFormed() {
  for (std::size_t i = 0; i < kTopics.size(); ++i) {
    const TopicSpec& t = kTopics[i];
    if (t.name.substr(0, 3) != "rt/" || t.type_name.empty() || t.qos.history_depth < 1) return false;
    // A name appears once per group (rt/cmd_vel: Twist for the stack, TwistStamped
    // among the ROS 2 outputs).
    for (std::size_t k = 0; k < i; ++k) {
      if (kTopics[k].name == t.name && kTopics[k].group == t.group) return false;
    }
  }
  return true;
}
}  // namespace detail
static_assert(detail::RowsAreInIdOrder(), "kTopics: one row per TopicId, in the enum's order");
static_assert(detail::RowsAreWellFormed(),
              "kTopics: names start with rt/, once per group; a type; history depth >= 1");

inline constexpr const TopicSpec& kCmdVel = Topic(TopicId::kCmdVel);
inline constexpr const TopicSpec& kRoverCmd = Topic(TopicId::kRoverCmd);
inline constexpr const TopicSpec& kEstop = Topic(TopicId::kEstop);
inline constexpr const TopicSpec& kState = Topic(TopicId::kState);
inline constexpr const TopicSpec& kStateDecimated = Topic(TopicId::kStateDecimated);
inline constexpr const TopicSpec& kDescription = Topic(TopicId::kDescription);
inline constexpr const TopicSpec& kDiagnostics = Topic(TopicId::kDiagnostics);
inline constexpr const TopicSpec& kWheelCmd = Topic(TopicId::kWheelCmd);
inline constexpr const TopicSpec& kSensors = Topic(TopicId::kSensors);
inline constexpr const TopicSpec& kDashboardImage = Topic(TopicId::kDashboardImage);
inline constexpr const TopicSpec& kSimTruth = Topic(TopicId::kSimTruth);
inline constexpr const TopicSpec& kSimTerrain = Topic(TopicId::kSimTerrain);
inline constexpr const TopicSpec& kPrediction = Topic(TopicId::kPrediction);
inline constexpr const TopicSpec& kSceneTransforms = Topic(TopicId::kSceneTransforms);
inline constexpr const TopicSpec& kSceneUpdate = Topic(TopicId::kSceneUpdate);
inline constexpr const TopicSpec& kLiveStatus = Topic(TopicId::kLiveStatus);
inline constexpr const TopicSpec& kSnapshotRequest = Topic(TopicId::kSnapshotRequest);
inline constexpr const TopicSpec& kCmdVelStamped = Topic(TopicId::kCmdVelStamped);
inline constexpr const TopicSpec& kOdom = Topic(TopicId::kOdom);
inline constexpr const TopicSpec& kTf = Topic(TopicId::kTf);
inline constexpr const TopicSpec& kTfStatic = Topic(TopicId::kTfStatic);
inline constexpr const TopicSpec& kJointStates = Topic(TopicId::kJointStates);
inline constexpr const TopicSpec& kRosDiagnostics = Topic(TopicId::kRosDiagnostics);
inline constexpr const TopicSpec& kRobotDescription = Topic(TopicId::kRobotDescription);

/// Whether a topic carries every Nth sample of another (its seq has gaps by design, so
/// a gap there is no loss).
constexpr bool IsDecimatedCopy(std::string_view dds_name) { return dds_name == kStateDecimated.name; }

/// The ROS 2 topic name of a DDS topic name ("rt/rover/state" -> "/rover/state").
constexpr std::string_view RosName(std::string_view dds_name) {
  return dds_name.substr(0, 3) == "rt/" ? dds_name.substr(2) : dds_name;
}

}  // namespace rover::topics
