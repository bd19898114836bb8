// rover-vehicle in the ROS 2 ecosystem, end to end on a private DDS domain:
//  1. A recording of the running vehicle (rover-bridge record) decodes with an
//     independent ROS 2 decoder (tests/interop/mcap_reader/read_ros2_std.mjs: Foxglove's
//     ROS 2 CDR reader with the standard ROS 2 definitions): Odometry, TFMessage (tf and tf_static),
//     JointState, DiagnosticArray, String. The TF tree is complete and its wheel
//     centres are the model's geometry at the published joint angles (1 mm); odometry
//     on `flat` tracks the simulator's truth within 2 % of the distance travelled; the
//     URDF parses (check_urdf) and its moving joints are rt/joint_states' names.
//  2. The whole stack (vehicle on step40, operator mission, bridge with the 3D scene)
//     recorded with `--profile ros2`: every channel has its ROS 2 topic and type name
//     (tf2_msgs/msg/TFMessage, ...), a ros2idl schema Foxglove's readers parse and
//     decode, and offered_qos_profiles as rosbag2 writes them; `play` of that file is
//     received by readers of the standard DDS types (tf2_msgs::msg::dds_::TFMessage_,
//     ...), every /tf, /odom and /joint_states sample equal to the recorded one.
//  3. cmd_vel.stamped: fresh TwistStamped samples drive the vehicle; a stale-stamped
//     stream never moves it, and the rejections are counted in rt/diagnostics.
#include <signal.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <set>

#include "rover/common/clock.hpp"
#include "ros2_msgsPubSubTypes.h"
#include "rover/model/screws.hpp"
#include "run_score.hpp"
#include "stack_test.hpp"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

class Ros2Outputs : public StackTest {};

Eigen::Isometry3d ToIso(const nlohmann::json& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(t["t"][0], t["t"][1], t["t"][2]);
  X.linear() = Eigen::Quaterniond(t["q"][3].get<double>(), t["q"][0].get<double>(), t["q"][1].get<double>(),
                                  t["q"][2].get<double>())
                   .normalized()
                   .toRotationMatrix();
  return X;
}

TEST_F(Ros2Outputs, RecordingDecodesWithRos2DecodersAndMatchesTheModelAndTheTruth) {
  ROVER_REQUIRE_NODE_READERS();
  const std::string recording = (out_ / "ros2.mcap").string();
  // rt/diagnostics as the bridge records it: the test waits for a stopped-state sample.
  std::mutex diag_mutex;
  std::vector<diagnostic_msgs::msg::dds_::DiagnosticArray_> diags;
  auto diag_reader_created = dds::Reader<diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType>::Create(
      *participant_, topics::kRosDiagnostics,
      [&](const diagnostic_msgs::msg::dds_::DiagnosticArray_& d, const dds::SampleMeta&) {
        std::lock_guard<std::mutex> lock(diag_mutex);
        diags.push_back(d);
      });
  ASSERT_TRUE(diag_reader_created.ok()) << diag_reader_created.status().message();
  auto diag_reader = std::move(diag_reader_created).value();
  auto bridge = Process::Start({ROVER_BRIDGE_BIN, "record", "--domain", D(), "-o", recording});
  auto vehicle = Process::Start(Vehicle({"--course", "flat"}));
  ASSERT_TRUE(bridge && vehicle);
  ASSERT_TRUE(WaitUntil([&] { return monitor_->Count() > 0; }, 20s)) << vehicle->LogTail();
  // The recorder has a reader on every ROS 2 topic the checks below decode (it creates
  // one per discovered topic and says so), so the drive is recorded from its start.
  ASSERT_TRUE(WaitUntil(
      [&] {
        const std::string log = ReadFile(bridge->log_path());
        for (const char* topic : {"rt/odom ", "rt/tf ", "rt/tf_static ", "rt/joint_states ",
                                  "rt/diagnostics ", "rt/robot_description "}) {
          if (log.find(std::string("recording ") + topic) == std::string::npos) return false;
        }
        return true;
      },
      20s))
      << bridge->LogTail();
  // 4 s forward (the simulator's truth is along the unrolled track), then the watchdog
  // stops the rover.
  auto cmd = Process::Start({ROVER_TEST_COMMANDER_BIN, "--domain", D(), "--vx", "0.5", "--duration", "4"});
  ASSERT_TRUE(cmd);
  ASSERT_TRUE(cmd->Wait(30s).has_value());
  ASSERT_TRUE(WaitUntil(
      [&] {
        msg::VehicleState s;
        return monitor_->HasLatest(&s) && s.mode() == msg::MODE_STOPPED_NO_COMMAND &&
               std::abs(s.measured_twist().linear_mps().x()) < 1e-3;
      },
      10s))
      << vehicle->LogTail();
  // A diagnostics sample published in the stopped state (the watchdog status warns).
  std::size_t diags_at_stop = 0;
  {
    std::lock_guard<std::mutex> lock(diag_mutex);
    diags_at_stop = diags.size();
  }
  ASSERT_TRUE(WaitUntil(
      [&] {
        std::lock_guard<std::mutex> lock(diag_mutex);
        return diags.size() > diags_at_stop + 1;
      },
      10s))
      << vehicle->LogTail();
  vehicle->Signal(SIGINT);
  ASSERT_TRUE(vehicle->Wait(10s).has_value());
  bridge->Signal(SIGINT);
  ASSERT_TRUE(bridge->Wait(20s).has_value()) << bridge->LogTail();

  nlohmann::json json;
  const CommandResult read = RunNodeReader("read_ros2_std.mjs", recording, "", &json);
  ASSERT_EQ(read.exit_code, 0) << read.output.substr(0, 3000);
  ASSERT_FALSE(json.is_discarded()) << read.output.substr(0, 2000);
  EXPECT_GT(json["counts"]["rt/odom"].get<int>(), 100);
  EXPECT_GT(json["counts"]["rt/tf"].get<int>(), 100);
  EXPECT_GT(json["counts"]["rt/joint_states"].get<int>(), 100);
  EXPECT_GE(json["counts"]["rt/diagnostics"].get<int>(), 2);

  // Odometry against the simulator's truth (rt/rover/sim/truth in the recording, joined
  // to the states on sensor_seq), both at rest after the drive; both start at the origin.
  const RunScore score = ScoreRecording(recording);
  ASSERT_GT(score.joined, 100u) << score.Describe();
  const double travelled = score.path_m;
  const auto& odom = json["odom"].back();
  EXPECT_EQ(odom["frame"], "odom");
  EXPECT_EQ(odom["child"], "base_link");
  const double err = std::hypot(odom["p"][0].get<double>() - score.true_displacement_m[0],
                                odom["p"][1].get<double>() - score.true_displacement_m[1]);
  EXPECT_GT(travelled, 1.5);
  EXPECT_LE(err, 0.02 * travelled) << "odometry " << odom["p"] << " truth (" << score.true_displacement_m[0]
                                   << ", " << score.true_displacement_m[1] << "), travelled " << travelled
                                   << " m";
  std::printf("odometry error %.4f m over %.3f m travelled (%.2f %%)\n", err, travelled,
              100.0 * err / travelled);
  // rt/rover/state's pose is that odometry.
  const auto states = monitor_->Snapshot();
  ASSERT_FALSE(states.empty());
  EXPECT_NEAR(states.back().position_w_m().x(), odom["p"][0].get<double>(), 0.01);
  if (std::getenv("ROS2_OUTPUTS_DEBUG") != nullptr) {
    for (std::size_t i = 0; i < json["odom"].size(); i += 25)
      std::printf("odom %s\n", json["odom"][i].dump().c_str());
    std::printf("js %s\n", json["joint_states"].back().dump().c_str());
  }
  // The pose covariance grew along the way.
  EXPECT_GT(odom["pose_var"][0].get<double>(), json["odom"][0]["pose_var"][0].get<double>());

  // TF: complete (every frame reaches odom through tf + tf_static) and consistent with
  // the model's geometry at the joint angles published with the same stamp.
  std::map<std::string, nlohmann::json> joints_by_stamp;
  for (const auto& js : json["joint_states"]) joints_by_stamp[js["stamp_ns"].get<std::string>()] = js;
  std::map<int64_t, const msg::VehicleState*> state_by_stamp;
  for (const auto& s : states) state_by_stamp[s.stamp_ns()] = &s;
  const model::Geometry geometry;  // the vehicle runs the default geometry
  int checked = 0;
  for (std::size_t k = json["tf"].size() / 2; k < json["tf"].size() && checked < 20; ++k) {
    const auto& tf = json["tf"][k];
    const auto js_it = joints_by_stamp.find(tf["stamp_ns"].get<std::string>());
    if (js_it == joints_by_stamp.end()) continue;
    std::map<std::string, nlohmann::json> by_child;
    for (const auto& t : tf["transforms"]) by_child[t["child"]] = t;
    for (const auto& t : json["tf_static"]) by_child[t["child"]] = t;
    const auto in_frame = [&](std::string frame, const std::string& root) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      for (int depth = 0; frame != root; ++depth) {
        const auto it = by_child.find(frame);
        if (it == by_child.end() || depth > 10) {
          ADD_FAILURE() << frame << " does not reach " << root;
          return X;
        }
        X = ToIso(it->second) * X;
        frame = it->second["parent"].get<std::string>();
      }
      return X;
    };
    for (const auto& [child, t] : by_child) (void)in_frame(child, "odom");
    const auto& js = js_it->second;
    std::map<std::string, double> q;
    for (std::size_t i = 0; i < js["name"].size(); ++i) q[js["name"][i]] = js["position"][i];
    // The joint angles are the estimate rt/rover/state published with this stamp.
    const auto st = state_by_stamp.find(std::stoll(js["stamp_ns"].get<std::string>()));
    if (st != state_by_stamp.end()) {
      EXPECT_DOUBLE_EQ(q["front_pitch_joint"], st->second->front().alpha_rad());
      EXPECT_DOUBLE_EQ(q["rear_roll_joint"], st->second->rear().beta_rad());
    }
    model::Configuration config;
    config.front.alpha_rad = q["front_pitch_joint"];
    config.front.beta_rad = q["front_roll_joint"];
    config.rear.alpha_rad = q["rear_pitch_joint"];
    config.rear.beta_rad = q["rear_roll_joint"];
    const std::array<std::pair<const char*, int>, 6> wheels{{{"front_right", 1},
                                                             {"front_left", 1},
                                                             {"central_right", 0},
                                                             {"central_left", 0},
                                                             {"rear_right", 2},
                                                             {"rear_left", 2}}};
    for (std::size_t w = 0; w < 6; ++w) {
      const model::PodFrames f = model::ComputePodFrames(geometry, config, wheels[w].second);
      const Eigen::Vector3d expected =
          f.p_OC_B + (w % 2 == 0 ? -1.0 : 1.0) * geometry.half_track_m * f.X_BK.rotation().col(1);
      const Eigen::Vector3d got =
          in_frame(std::string(wheels[w].first) + "_wheel_link", "base_link").translation();
      EXPECT_LT((got - expected).norm(), 1e-3) << wheels[w].first;
    }
    ++checked;
  }
  EXPECT_GE(checked, 10);

  // URDF: parses, and its moving joints are exactly rt/joint_states' names.
  const std::string urdf = json["robot_description"];
  const std::string urdf_path = (out_ / "rover.urdf").string();
  std::ofstream(urdf_path) << urdf;
  if (std::system("command -v check_urdf >/dev/null 2>&1") == 0) {
    const CommandResult check = RunCommand("check_urdf '" + urdf_path + "' 2>&1");
    EXPECT_EQ(check.exit_code, 0) << check.output;
    EXPECT_NE(check.output.find("Successfully Parsed XML"), std::string::npos) << check.output;
  } else if (std::getenv("CI") != nullptr) {
    ADD_FAILURE() << "check_urdf missing (liburdfdom-tools: scripts/setup.sh)";
  }
  std::set<std::string> urdf_moving;
  const std::regex joint_re("<joint name=\"([^\"]+)\" type=\"(revolute|continuous)\">");
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), joint_re); it != std::sregex_iterator();
       ++it) {
    urdf_moving.insert((*it)[1]);
  }
  std::set<std::string> js_names;
  for (const auto& n : json["joint_states"].back()["name"]) js_names.insert(n.get<std::string>());
  EXPECT_EQ(urdf_moving, js_names);
  EXPECT_EQ(js_names.size(), 10u);

  // Diagnostics: five statuses; stopped by the watchdog at the end.
  const auto& diag = json["diagnostics"];
  ASSERT_EQ(diag.size(), 5u);
  EXPECT_EQ(diag[0]["name"], "rover-vehicle: control loop");
  EXPECT_EQ(diag[1]["name"], "rover-vehicle: watchdog");
  EXPECT_EQ(diag[1]["level"], 1) << diag[1];
  EXPECT_LT(diag[3]["level"].get<int>(), 2) << diag[3];  // the estimator has an estimate
  EXPECT_EQ(diag[4]["level"], 0) << diag[4];             // plant healthy
}

// The ROS 2 type of every DDS type the stack publishes, as ROS 2 tools name them: the
// test's own table, not the recorder's mapping.
const std::map<std::string, std::string>& Ros2TypeOf() {
  static const std::map<std::string, std::string> kTypes = {
      {"rover::msg::BodyTwistCommand", "rover_msgs/msg/BodyTwistCommand"},
      {"rover::msg::EmergencyStop", "rover_msgs/msg/EmergencyStop"},
      {"rover::msg::VehicleState", "rover_msgs/msg/VehicleState"},
      {"rover::msg::VehicleDescription", "rover_msgs/msg/VehicleDescription"},
      {"rover::msg::Diagnostics", "rover_msgs/msg/Diagnostics"},
      {"rover::msg::WheelCommand", "rover_msgs/msg/WheelCommand"},
      {"rover::msg::SensorFrame", "rover_msgs/msg/SensorFrame"},
      {"rover::msg::SimTruth", "rover_msgs/msg/SimTruth"},
      {"rover::msg::Prediction", "rover_msgs/msg/Prediction"},
      {"foxglove::CompressedImage", "foxglove_msgs/msg/CompressedImage"},
      {"foxglove::FrameTransforms", "foxglove_msgs/msg/FrameTransforms"},
      {"foxglove::SceneUpdate", "foxglove_msgs/msg/SceneUpdate"},
      {"geometry_msgs::msg::dds_::Twist_", "geometry_msgs/msg/Twist"},
      {"geometry_msgs::msg::dds_::TwistStamped_", "geometry_msgs/msg/TwistStamped"},
      {"nav_msgs::msg::dds_::Odometry_", "nav_msgs/msg/Odometry"},
      {"tf2_msgs::msg::dds_::TFMessage_", "tf2_msgs/msg/TFMessage"},
      {"sensor_msgs::msg::dds_::JointState_", "sensor_msgs/msg/JointState"},
      {"diagnostic_msgs::msg::dds_::DiagnosticArray_", "diagnostic_msgs/msg/DiagnosticArray"},
      {"std_msgs::msg::dds_::String_", "std_msgs/msg/String"},
  };
  return kTypes;
}

// offered_qos_profiles as rosbag2_storage_mcap writes one discovered publisher (numeric
// rmw enums: reliability 1 reliable / 2 best effort, durability 1 transient local / 2
// volatile; history unknown, depth 0, infinite durations).
std::string Rosbag2OfferedQos(const topics::QosSpec& qos) {
  const std::string infinite = "\n    sec: 2147483647\n    nsec: 4294967295";
  return "- history: 3\n  depth: 0\n  reliability: " +
         std::string(qos.reliability == topics::Reliability::kReliable ? "1" : "2") +
         "\n  durability: " + std::string(qos.durability == topics::Durability::kVolatile ? "2" : "1") +
         "\n  deadline:" + infinite + "\n  lifespan:" + infinite + "\n  liveliness: 1" +
         "\n  liveliness_lease_duration:" + infinite + "\n  avoid_ros_namespace_conventions: false";
}

// Every channel of read_ros2.mjs's `topics` is a topic of the stack (kTopics) under its
// ROS name, with its ROS 2 type, ros2idl schema, cdr messages and the QoS its writer
// offers; `required` must all be there.
void ExpectChannelsAsRosbag2Writes(const nlohmann::json& channels, const std::set<std::string>& required) {
  for (const std::string& topic : required) EXPECT_TRUE(channels.contains(topic)) << topic << " not recorded";
  for (const auto& [topic, c] : channels.items()) {
    SCOPED_TRACE(topic);
    const topics::TopicSpec* spec = nullptr;
    for (const auto& row : topics::kTopics) {
      if (topic == "/" + std::string(row.name.substr(3)) && spec == nullptr) spec = &row;
    }
    ASSERT_NE(spec, nullptr) << "not a topic of the stack";
    const auto type = Ros2TypeOf().find(std::string(spec->type_name));
    ASSERT_NE(type, Ros2TypeOf().end()) << spec->type_name;
    EXPECT_EQ(c["schemaName"].get<std::string>(), type->second);
    EXPECT_EQ(c["schemaEncoding"].get<std::string>(), "ros2idl");
    EXPECT_EQ(c["messageEncoding"].get<std::string>(), "cdr");
    ASSERT_TRUE(c["metadata"].contains("offered_qos_profiles"));
    EXPECT_EQ(c["metadata"]["offered_qos_profiles"].get<std::string>(), Rosbag2OfferedQos(spec->qos));
    EXPECT_EQ(c["decoded"].get<int>(), c["count"].get<int>());
    EXPECT_GT(c["count"].get<int>(), 0);
  }
}

// rt/tf, rt/odom and rt/joint_states read with the standard DDS types (the ROS 2
// mangled names), kept in read_ros2_std.mjs's JSON form, by header stamp.
class StandardTopicReaders {
 public:
  explicit StandardTopicReaders(dds::Participant& participant) {
    auto tf = dds::Reader<tf2_msgs::msg::dds_::TFMessage_PubSubType>::Create(
        participant, topics::kTf, [this](const tf2_msgs::msg::dds_::TFMessage_& m, const dds::SampleMeta&) {
          nlohmann::json transforms = nlohmann::json::array();
          for (const auto& t : m.transforms()) {
            const auto& x = t.transform();
            transforms.push_back(
                {{"parent", t.header().frame_id()},
                 {"child", t.child_frame_id()},
                 {"t", {x.translation().x(), x.translation().y(), x.translation().z()}},
                 {"q", {x.rotation().x(), x.rotation().y(), x.rotation().z(), x.rotation().w()}}});
          }
          if (!m.transforms().empty())
            Add("tf", StampNs(m.transforms()[0].header()), {{"transforms", transforms}});
        });
    auto odom = dds::Reader<nav_msgs::msg::dds_::Odometry_PubSubType>::Create(
        participant, topics::kOdom, [this](const nav_msgs::msg::dds_::Odometry_& m, const dds::SampleMeta&) {
          const auto& p = m.pose().pose();
          Add("odom", StampNs(m.header()),
              {{"frame", m.header().frame_id()},
               {"child", m.child_frame_id()},
               {"p", {p.position().x(), p.position().y(), p.position().z()}},
               {"q", {p.orientation().x(), p.orientation().y(), p.orientation().z(), p.orientation().w()}},
               {"twist_vx", m.twist().twist().linear().x()}});
        });
    auto joints = dds::Reader<sensor_msgs::msg::dds_::JointState_PubSubType>::Create(
        participant, topics::kJointStates,
        [this](const sensor_msgs::msg::dds_::JointState_& m, const dds::SampleMeta&) {
          Add("joint_states", StampNs(m.header()),
              {{"name", m.name()}, {"position", m.position()}, {"velocity", m.velocity()}});
        });
    ok_ = tf.ok() && odom.ok() && joints.ok();
    if (!ok_) return;
    tf_ = std::move(tf).value();
    odom_ = std::move(odom).value();
    joints_ = std::move(joints).value();
  }
  bool ok() const { return ok_; }
  /// topic ("tf", "odom", "joint_states") -> stamp_ns -> the samples with that stamp.
  std::map<std::string, std::map<std::string, std::vector<nlohmann::json>>> Received() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }

 private:
  static std::string StampNs(const std_msgs::msg::dds_::Header_& h) {
    return std::to_string(static_cast<int64_t>(h.stamp().sec()) * 1000000000 + h.stamp().nanosec());
  }
  void Add(const std::string& topic, const std::string& stamp_ns, nlohmann::json value) {
    std::lock_guard<std::mutex> lock(mutex_);
    received_[topic][stamp_ns].push_back(std::move(value));
  }
  mutable std::mutex mutex_;
  std::map<std::string, std::map<std::string, std::vector<nlohmann::json>>> received_;
  bool ok_ = false;
  std::unique_ptr<dds::Reader<tf2_msgs::msg::dds_::TFMessage_PubSubType>> tf_;
  std::unique_ptr<dds::Reader<nav_msgs::msg::dds_::Odometry_PubSubType>> odom_;
  std::unique_ptr<dds::Reader<sensor_msgs::msg::dds_::JointState_PubSubType>> joints_;
};

// Each sample received on `topic` equals the recorded one with its header stamp
// (`recorded`: read_ros2_std.mjs's list for the topic) in `fields`, and every recorded
// sample came back once.
void ExpectPlayedAsRecorded(const nlohmann::json& recorded,
                            const std::map<std::string, std::vector<nlohmann::json>>& received,
                            const std::string& topic, const std::vector<std::string>& fields) {
  SCOPED_TRACE(topic);
  std::map<std::string, const nlohmann::json*> by_stamp;
  for (const auto& r : recorded) by_stamp[r["stamp_ns"].get<std::string>()] = &r;
  std::size_t samples = 0;
  for (const auto& [stamp, values] : received) {
    const auto it = by_stamp.find(stamp);
    ASSERT_NE(it, by_stamp.end()) << "played a sample that was not recorded, stamp " << stamp;
    for (const auto& v : values) {
      ++samples;
      for (const std::string& f : fields) EXPECT_EQ(v[f], (*it->second)[f]) << f << " at stamp " << stamp;
    }
  }
  EXPECT_EQ(samples, recorded.size());
  EXPECT_GT(samples, 100u);
  std::printf("%s: %zu of %zu recorded samples played back equal\n", topic.c_str(), samples, recorded.size());
}

TEST_F(Ros2Outputs, Ros2RecordingOfTheStackNamesTheRos2TypesAndPlaysBackOnTheStandardDdsTypes) {
  ROVER_REQUIRE_NODE_READERS();
  // The stack as a user runs it: the vehicle with its ROS 2 outputs over the step, the
  // operator's mission, the bridge recording the ros2 profile with the 3D scene (which
  // the bridge publishes from its live session: --live on any free port).
  const std::string recording = (out_ / "stack_ros2.mcap").string();
  auto bridge = Process::Start({ROVER_BRIDGE_BIN, "record", "--domain", D(), "-o", recording, "--profile",
                                "ros2", "--live", "--port", "0", "--scene"});
  auto vehicle = Process::Start(Vehicle({"--course", "step40"}));
  ASSERT_TRUE(bridge && vehicle);
  ASSERT_TRUE(WaitUntil([&] { return monitor_->Count() > 0; }, 20s)) << vehicle->LogTail();
  auto op = Process::Start({ROVER_OPERATOR_BIN, "--domain", D(), "--mission",
                            std::string(ROVER_SOURCE_DIR) + "/missions/step_climb.mission", "--output-dir",
                            (out_ / "snapshots").string(), "--wait-for-vehicle", "20"});
  ASSERT_TRUE(op);
  const auto op_code = op->Wait(60s);
  ASSERT_TRUE(op_code.has_value()) << op->LogTail();
  EXPECT_EQ(*op_code, 0) << op->LogTail();
  ASSERT_TRUE(WaitAtRest(*monitor_, 10s)) << vehicle->LogTail();
  vehicle->Signal(SIGINT);
  ASSERT_TRUE(vehicle->Wait(10s).has_value());
  bridge->Signal(SIGINT);
  ASSERT_EQ(bridge->Wait(20s).value_or(-1), 0) << bridge->LogTail();

  // Foxglove's ROS 2 readers: every channel parses (ros2idl) and decodes.
  nlohmann::json channels;
  const CommandResult read = RunNodeReader("read_ros2.mjs", recording, "--last 0", &channels);
  ASSERT_EQ(read.exit_code, 0) << read.output.substr(0, 3000);
  ASSERT_FALSE(channels.is_discarded()) << read.output.substr(0, 2000);
  EXPECT_EQ(channels["profile"].get<std::string>(), "ros2");
  ExpectChannelsAsRosbag2Writes(
      channels["topics"],
      {"/odom", "/tf", "/tf_static", "/joint_states", "/diagnostics", "/robot_description", "/rover/state",
       "/rover/description", "/rover/cmd", "/rover/diagnostics", "/rover/sim/truth",
       "/rover/scene/transforms", "/rover/scene/update"});
  // ... and the standard topics with ROS 2's own definitions.
  nlohmann::json recorded;
  const CommandResult read_std = RunNodeReader("read_ros2_std.mjs", recording, "", &recorded);
  ASSERT_EQ(read_std.exit_code, 0) << read_std.output.substr(0, 3000);
  ASSERT_FALSE(recorded.is_discarded()) << read_std.output.substr(0, 2000);

  // play publishes the file on the DDS names and standard DDS types ROS 2 uses.
  const int play_domain = FreshDomainId();
  dds::ParticipantOptions options;
  options.domain_id = play_domain;
  options.name = "ros2_outputs_test_play";
  auto play_participant_created = dds::Participant::Create(options);
  ASSERT_TRUE(play_participant_created.ok()) << play_participant_created.status().message();
  auto play_participant = std::move(play_participant_created).value();
  StandardTopicReaders readers(*play_participant);
  ASSERT_TRUE(readers.ok());
  auto play = Process::Start({ROVER_BRIDGE_BIN, "play", recording, "--domain", std::to_string(play_domain),
                              "--rate", "2", "--topic", "/tf", "--topic", "/odom", "--topic", "/joint_states",
                              "--wait-subscribers", "1"});
  ASSERT_TRUE(play);
  const auto play_code = play->Wait(90s);
  ASSERT_TRUE(play_code.has_value()) << play->LogTail();
  EXPECT_EQ(*play_code, 0) << play->LogTail();
  const std::string log = ReadFile(play->log_path());
  for (const char* type : {"tf2_msgs::msg::dds_::TFMessage_", "nav_msgs::msg::dds_::Odometry_",
                           "sensor_msgs::msg::dds_::JointState_"})
    EXPECT_NE(log.find(type), std::string::npos) << type << "\n" << log;
  auto received = readers.Received();
  ExpectPlayedAsRecorded(recorded["tf"], received["tf"], "tf", {"transforms"});
  ExpectPlayedAsRecorded(recorded["odom"], received["odom"], "odom",
                         {"frame", "child", "p", "q", "twist_vx"});
  ExpectPlayedAsRecorded(recorded["joint_states"], received["joint_states"], "joint_states",
                         {"name", "position", "velocity"});
}

class StampedCmdVel {
 public:
  explicit StampedCmdVel(dds::Participant& participant) {
    auto writer = dds::Writer<geometry_msgs::msg::dds_::TwistStamped_PubSubType>::Create(
        participant, topics::kCmdVelStamped);
    if (writer.ok()) writer_ = std::move(writer).value();
  }
  bool ok() const { return writer_ != nullptr; }
  // Sends at 50 Hz for `seconds`, stamped `age_s` in the past.
  void Send(double vx, double age_s, double seconds) {
    geometry_msgs::msg::dds_::TwistStamped_ m;
    m.header().frame_id("base_link");
    m.twist().linear().x(vx);
    const auto& clock = rover::SystemClock::Instance();
    const int64_t end = clock.MonotonicNs() + rover::SToNs(seconds);
    while (clock.MonotonicNs() < end) {
      const int64_t stamp = clock.WallNs() - rover::SToNs(age_s);
      m.header().stamp().sec(static_cast<int32_t>(stamp / 1000000000));
      m.header().stamp().nanosec(static_cast<uint32_t>(stamp % 1000000000));
      writer_->Write(m);
      std::this_thread::sleep_for(20ms);
    }
  }
  dds::Writer<geometry_msgs::msg::dds_::TwistStamped_PubSubType>& writer() { return *writer_; }

 private:
  std::unique_ptr<dds::Writer<geometry_msgs::msg::dds_::TwistStamped_PubSubType>> writer_;
};

TEST_F(Ros2Outputs, StampedTwistsDriveAndAStaleStreamDoesNotMove) {
  std::mutex m;
  std::vector<diagnostic_msgs::msg::dds_::DiagnosticArray_> diags;
  auto diag_reader_created2 = dds::Reader<diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType>::Create(
      *participant_, topics::kRosDiagnostics,
      [&](const diagnostic_msgs::msg::dds_::DiagnosticArray_& d, const dds::SampleMeta&) {
        std::lock_guard<std::mutex> lock(m);
        diags.push_back(d);
      });
  ASSERT_TRUE(diag_reader_created2.ok()) << diag_reader_created2.status().message();
  auto diag_reader = std::move(diag_reader_created2).value();
  StampedCmdVel cmd(*participant_);
  ASSERT_TRUE(cmd.ok());
  auto vehicle = Process::Start(Vehicle({"--course", "flat", "--cmd-vel-stamped", "--estimator", "truth"}));
  ASSERT_TRUE(vehicle);
  ASSERT_TRUE(WaitUntil([&] { return monitor_->Count() > 0; }, 20s)) << vehicle->LogTail();
  ASSERT_TRUE(cmd.writer().WaitForReaders(1, 20s));

  // A stale stream first (0.5 s old, cmd_vel_timeout 0.25 s): the rover never moves.
  const std::size_t before_stale = monitor_->Count();
  cmd.Send(0.5, 0.5, 2.0);
  auto states = monitor_->Snapshot();
  ASSERT_GT(states.size(), before_stale + 50);
  for (std::size_t i = before_stale; i < states.size(); ++i) {
    ASSERT_EQ(MaxAbsWheelCommand(states[i]), 0.0) << "state " << i << " mode " << states[i].mode();
    ASSERT_NE(states[i].mode(), msg::MODE_DRIVING);
  }
  EXPECT_LT(std::abs(states.back().position_w_m().x()), 1e-3);
  // ... and the rejections are counted in rt/diagnostics' command-source status.
  ASSERT_TRUE(WaitUntil(
      [&] {
        std::lock_guard<std::mutex> lock(m);
        for (const auto& d : diags) {
          for (const auto& s : d.status()) {
            if (s.name() != "rover-vehicle: command source") continue;
            for (const auto& kv : s.values()) {
              if (kv.key() == "rejected_stale_cmd_vel_last_period" && kv.value() != "0" && s.level() == 1) {
                return true;
              }
            }
          }
        }
        return false;
      },
      5s));

  // Fresh stamps drive it.
  cmd.Send(0.5, 0.0, 2.0);
  msg::VehicleState s;
  ASSERT_TRUE(monitor_->HasLatest(&s));
  EXPECT_EQ(s.mode(), msg::MODE_DRIVING) << s.mode_detail();
  EXPECT_GT(s.position_w_m().x(), 0.3);
  EXPECT_EQ(s.command_source(), "cmd_vel");

  // Stale again: stops (the source commands zero), not just at the watchdog.
  cmd.Send(0.5, 0.5, 1.0);
  ASSERT_TRUE(monitor_->HasLatest(&s));
  EXPECT_EQ(MaxAbsWheelCommand(s), 0.0);
  EXPECT_EQ(s.mode(), msg::MODE_STOPPED) << s.mode_detail();
  vehicle->Signal(SIGINT);
  EXPECT_TRUE(vehicle->Wait(10s).has_value());
}

}  // namespace
}  // namespace rover::testing
