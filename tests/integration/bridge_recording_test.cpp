// rover-bridge recording the running vehicle (separate processes, a private domain):
//  1. Split recording: every file opens on its own, with rt/rover/description (a
//     transient-local topic published once) written first.
//  2. `record --profile ros2`: the file is what rosbag2 writes (ROS names and types,
//     ros2idl schemas, offered_qos_profiles); Foxglove's ROS 2 decoders (Node,
//     tests/interop/mcap_reader/read_ros2.mjs) decode /rover/state field by field as the
//     vehicle published it, and /cmd_vel as the test published it; `play` publishes the
//     ros2 recording back on DDS.
//  3. Snapshot mode through a mission with an e-stop: one file, spanning [t_estop - S,
//     t_estop + S2] to within a state period, opening with rt/rover/description and the
//     other latched topics, decoded by @mcap/core and Foxglove's CDR reader.
#include <signal.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <map>

#include "geometry_msgsPubSubTypes.h"
#include "rover/dds/cdr.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/mcap/reader.hpp"
#include "stack_test.hpp"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

class BridgeRecording : public StackTest {
 protected:
  // Records the vehicle for about `seconds` of its states; returns the bridge's exit code.
  int RecordVehicle(const std::vector<std::string>& record_args, double seconds,
                    const std::function<void()>& while_recording = {}) {
    std::vector<std::string> args = {ROVER_BRIDGE_BIN, "record", "--domain", D(), "--flush-interval", "0.2"};
    args.insert(args.end(), record_args.begin(), record_args.end());
    bridge_ = Process::Start(args);
    vehicle_ = Process::Start(Vehicle({"--course", "flat"}));
    if (!bridge_ || !vehicle_) return -1;
    if (!WaitUntil([&] { return monitor_->Count() > 0; }, 20s)) return -2;
    const std::size_t first = monitor_->Count();
    if (while_recording) while_recording();
    // Count states rather than the clock (a loaded machine is slow).
    const auto wanted = first + static_cast<std::size_t>(seconds * kStateRateHz);
    if (!WaitUntil([&] { return monitor_->Count() >= wanted; }, 60s)) return -3;
    std::this_thread::sleep_for(300ms);  // the bridge's reader is a hop behind ours
    bridge_->Signal(SIGINT);
    return bridge_->Wait(20s).value_or(-4);
  }

  std::unique_ptr<Process> bridge_;
  std::unique_ptr<Process> vehicle_;
};

TEST_F(BridgeRecording, EverySplitFileOpensWithTheLatchedDescription) {
  const std::string base = (out_ / "split.mcap").string();
  ASSERT_EQ(RecordVehicle({"-o", base, "--split-duration", "1"}, 4.0), 0) << bridge_->LogTail();
  std::vector<fs::path> files;
  for (std::size_t i = 0; fs::exists(out_ / ("split_00" + std::to_string(i) + ".mcap")); ++i) {
    files.push_back(out_ / ("split_00" + std::to_string(i) + ".mcap"));
  }
  ASSERT_GE(files.size(), 3u) << bridge_->LogTail();
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    mcap::Reader reader;
    ASSERT_TRUE(reader.Open(file.string()).ok());
    EXPECT_TRUE(reader.complete() && reader.warnings().empty());
    std::uint16_t description = 0;
    std::uint16_t state = 0;
    for (const auto& [id, channel] : reader.channels()) {
      if (channel.topic == "rt/rover/description") description = id;
      if (channel.topic == "rt/rover/state") state = id;
    }
    ASSERT_NE(description, 0) << "no rt/rover/description channel";
    EXPECT_NE(state, 0);
    const auto& counts = reader.statistics().channel_message_counts;
    ASSERT_EQ(counts.count(description), 1u);
    EXPECT_GE(counts.at(description), 1u);
    // From the second file on it is among the latched samples the recorder writes when
    // it opens a file (rt/rover/description, rt/tf_static, rt/robot_description, in
    // any order), so before the file's first state: a tool opening only that file has
    // it at once. In the first file it comes when discovery delivers it, which may be
    // after the first states (the recorder was started before the vehicle): present is
    // what holds there.
    if (file == files.front()) continue;
    bool description_before_state = false;
    bool saw_state = false;
    ASSERT_TRUE(reader
                    .ReadMessages({},
                                  [&](const mcap::MessageView& m) {
                                    if (m.channel.topic == "rt/rover/state") {
                                      saw_state = true;
                                      return false;
                                    }
                                    if (m.channel.topic == "rt/rover/description") {
                                      description_before_state = true;
                                    }
                                    return true;
                                  })
                    .ok());
    EXPECT_TRUE(saw_state);
    EXPECT_TRUE(description_before_state) << "the latched description comes after the first state";
  }
}

TEST_F(BridgeRecording, Ros2ProfileDecodesWithFoxglovesRos2DecodersAndPlaysBack) {
  const std::string recording = (out_ / "ros2.mcap").string();
  auto cmd_vel_created =
      dds::Writer<geometry_msgs::msg::dds_::Twist_PubSubType>::Create(*participant_, topics::kCmdVel);
  ASSERT_TRUE(cmd_vel_created.ok()) << cmd_vel_created.status().message();
  auto cmd_vel = std::move(cmd_vel_created).value();
  constexpr int kTwists = 10;
  const int code = RecordVehicle({"-o", recording, "--profile", "ros2"}, 3.0, [&] {
    (void)cmd_vel->WaitForReaders(2, 5s);  // the vehicle's and the bridge's
    for (int i = 0; i < kTwists; ++i) {
      geometry_msgs::msg::dds_::Twist_ t;
      t.linear().x(0.001 * (i + 1));
      t.angular().z(-0.002 * (i + 1));
      cmd_vel->Write(t);
      std::this_thread::sleep_for(20ms);
    }
  });
  ASSERT_EQ(code, 0) << (bridge_ ? bridge_->LogTail() : "");

  mcap::Reader reader;
  ASSERT_TRUE(reader.Open(recording).ok());
  EXPECT_EQ(reader.header().profile, "ros2");
  std::map<std::string, const mcap::Channel*> channels;
  for (const auto& [id, channel] : reader.channels()) channels[channel.topic] = &channel;
  for (const auto& [topic, type] :
       std::map<std::string, std::string>{{"/rover/state", "rover_msgs/msg/VehicleState"},
                                          {"/rover/description", "rover_msgs/msg/VehicleDescription"},
                                          {"/cmd_vel", "geometry_msgs/msg/Twist"}}) {
    ASSERT_EQ(channels.count(topic), 1u) << topic;
    const mcap::Channel& c = *channels[topic];
    EXPECT_EQ(c.message_encoding, "cdr");
    ASSERT_EQ(c.metadata.count("offered_qos_profiles"), 1u) << topic;
    const auto schema = reader.schemas().find(c.schema_id);
    ASSERT_NE(schema, reader.schemas().end()) << topic;
    EXPECT_EQ(schema->second.name, type);
    EXPECT_EQ(schema->second.encoding, "ros2idl");
  }
  EXPECT_NE(channels["/rover/description"]->metadata.at("offered_qos_profiles").find("durability: 1"),
            std::string::npos);  // transient local
  for (const auto& [topic, c] : channels) EXPECT_EQ(topic.rfind("rt/", 0), std::string::npos) << topic;

  ROVER_REQUIRE_NODE_READERS();
  nlohmann::json json;
  const CommandResult read = RunNodeReader("read_ros2.mjs", recording, "--last 500", &json);
  ASSERT_EQ(read.exit_code, 0) << read.output.substr(0, 3000);
  ASSERT_FALSE(json.is_discarded()) << read.output.substr(0, 2000);
  EXPECT_EQ(json["profile"].get<std::string>(), "ros2");
  const int compared = ForEachRecordedState(
      json["topics"]["/rover/state"]["lastMessages"], *monitor_,
      [](const nlohmann::json& v, const msg::VehicleState& e) {
        ExpectSameStateFields(v, e);
        EXPECT_EQ(v["mode_detail"].get<std::string>(), e.mode_detail());
        EXPECT_EQ(v["singular"].get<bool>(), e.singular());
        EXPECT_EQ(v["commanded_twist"]["linear_mps"]["x"].get<double>(),
                  e.commanded_twist().linear_mps().x());
        EXPECT_EQ(v["position_w_m"]["z"].get<double>(), e.position_w_m().z());
        EXPECT_EQ(v["orientation_wb"]["w"].get<double>(), e.orientation_wb().w());
        EXPECT_EQ(v["front"]["alpha_rad"].get<double>(), e.front().alpha_rad());
        for (std::size_t k = 0; k < 6; ++k) {
          EXPECT_EQ(v["wheel_rate_measured_radps"][k].get<double>(), e.wheel_rate_measured_radps()[k]);
        }
        EXPECT_EQ(v["command_source"].get<std::string>(), e.command_source());
        EXPECT_EQ(v["last_command_seq"].get<std::string>(), std::to_string(e.last_command_seq()));
        EXPECT_EQ(v["estop_latched"].get<bool>(), e.estop_latched());
      });
  EXPECT_GT(compared, 100) << "too few recorded states matched what the vehicle published";
  const auto& twists = json["topics"]["/cmd_vel"]["lastMessages"];
  ASSERT_EQ(twists.size(), static_cast<std::size_t>(kTwists));
  for (int i = 0; i < kTwists; ++i) {
    EXPECT_EQ(twists[i]["message"]["linear"]["x"].get<double>(), 0.001 * (i + 1));
    EXPECT_EQ(twists[i]["message"]["angular"]["z"].get<double>(), -0.002 * (i + 1));
  }
  EXPECT_EQ(json["topics"]["/rover/description"]["decoded"].get<int>(), 1);

  // play reads the ros2 profile: the states come back on rt/rover/state of a new domain.
  const int play_domain = FreshDomainId();
  dds::ParticipantOptions options;
  options.domain_id = play_domain;
  options.name = "bridge_recording_test_play";
  auto play_participant_created = dds::Participant::Create(options);
  ASSERT_TRUE(play_participant_created.ok()) << play_participant_created.status().message();
  auto play_participant = std::move(play_participant_created).value();
  StateMonitor replayed(*play_participant, "rover1");
  auto play = Process::Start({ROVER_BRIDGE_BIN, "play", recording, "--domain", std::to_string(play_domain),
                              "--rate", "4", "--topic", "/rover/state", "--wait-subscribers", "1"});
  ASSERT_TRUE(play);
  const auto play_code = play->Wait(60s);
  ASSERT_TRUE(play_code.has_value()) << play->LogTail();
  EXPECT_EQ(*play_code, 0) << play->LogTail();
  const auto back = replayed.Snapshot();
  std::map<std::uint64_t, msg::VehicleState> published;
  for (const auto& st : monitor_->Snapshot()) published[st.seq()] = st;
  EXPECT_GT(back.size(), 100u) << play->LogTail();
  int same = 0;
  for (const auto& s : back) {
    const auto it = published.find(s.seq());
    if (it != published.end() && it->second == s) ++same;
  }
  EXPECT_GT(same, 100) << "played states differ from the published ones";
}

TEST_F(BridgeRecording, AnEstopInAMissionLeavesOneSnapshotAroundItOpeningWithTheLatchedTopics) {
  constexpr double kBeforeS = 2.0;
  constexpr double kAfterS = 1.0;
  const fs::path dir = out_ / "snapshots";
  fs::create_directories(dir);
  // The e-stop trigger alone, so that the span is the e-stop's own (the vehicle's stop
  // and its diagnostics would extend it, docs/MCAP.md).
  bridge_ = Process::Start({ROVER_BRIDGE_BIN, "record", "--domain", D(), "--snapshot-duration",
                            std::to_string(kBeforeS), "--snapshot-after", std::to_string(kAfterS),
                            "--snapshot-dir", dir.string(), "--snapshot-on", "estop"});
  vehicle_ = Process::Start(Vehicle({"--course", "flat"}));
  ASSERT_TRUE(bridge_ && vehicle_);
  ASSERT_TRUE(WaitUntil([&] { return monitor_->Count() > 0; }, 20s)) << vehicle_->LogTail();
  auto op = Process::Start({ROVER_OPERATOR_BIN, "--domain", D(), "--mission",
                            std::string(ROVER_SOURCE_DIR) + "/missions/estop_demo.mission", "--output-dir",
                            (out_ / "operator").string(), "--wait-for-vehicle", "20"});
  ASSERT_TRUE(op);
  ASSERT_EQ(op->Wait(90s), 0) << op->LogTail();
  std::this_thread::sleep_for(1500ms);  // the snapshot closes kAfterS after the e-stop
  bridge_->Signal(SIGINT);
  ASSERT_EQ(bridge_->Wait(20s), 0) << bridge_->LogTail();

  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
  ASSERT_EQ(files.size(), 1u) << bridge_->LogTail();
  const std::string file = files[0].string();
  EXPECT_NE(file.find("_estop.mcap"), std::string::npos) << file;
  mcap::Reader reader;
  ASSERT_TRUE(reader.Open(file).ok());
  EXPECT_TRUE(reader.complete() && reader.warnings().empty());
  std::map<std::string, std::string> snapshot;
  for (const auto& m : reader.metadata()) {
    if (m.name == "roverlink.snapshot") snapshot = m.metadata;
  }
  ASSERT_EQ(snapshot["triggers"], "1");
  EXPECT_EQ(snapshot["trigger_0_kind"], "estop");
  const std::uint64_t t_estop = std::stoull(snapshot["trigger_0_time_ns"]);
  const std::uint64_t start = std::stoull(snapshot["start_ns"]);
  const std::uint64_t end = std::stoull(snapshot["end_ns"]);
  EXPECT_EQ(start, t_estop - static_cast<std::uint64_t>(kBeforeS * 1e9));
  EXPECT_EQ(end, t_estop + static_cast<std::uint64_t>(kAfterS * 1e9));

  std::vector<std::string> at_start;  // topics stamped with the start: the latched ones
  std::vector<std::uint64_t> state_times;
  bool estop_seen = false;
  ASSERT_TRUE(reader
                  .ReadMessages({},
                                [&](const mcap::MessageView& v) {
                                  const std::string& topic = v.channel.topic;
                                  if (v.message.log_time == start && state_times.empty())
                                    at_start.push_back(topic);
                                  if (topic == "rt/rover/state") state_times.push_back(v.message.log_time);
                                  if (topic == "rt/rover/estop" && v.message.log_time == t_estop) {
                                    const auto e =
                                        dds::FromCdr<msg::EmergencyStop>(v.message.data, v.message.data_size);
                                    estop_seen = e.ok() && e->engaged();
                                  }
                                  return true;
                                })
                  .ok());
  EXPECT_TRUE(estop_seen) << "the engaging e-stop is not in the snapshot at its trigger time";
  // The latched topics open the file, in the order they were received (the vehicle
  // publishes the description and tf_static within a millisecond: either comes first).
  EXPECT_NE(std::find(at_start.begin(), at_start.end(), "rt/rover/description"), at_start.end());
  for (const std::string& topic : at_start) {
    const bool latched = topic == "rt/rover/description" || topic == "rt/tf_static" ||
                         topic == "rt/robot_description" || topic == "rt/rover/estop";
    EXPECT_TRUE(latched) << topic << " opens the snapshot but is not latched";
  }
  // The states cover the span to within one state period at either end (plus 5 ms of
  // scheduling on a loaded host; three periods under AddressSanitizer, whose build's
  // timing is not the product's).
  ASSERT_GT(state_times.size(), static_cast<std::size_t>((kBeforeS + kAfterS) * kStateRateHz * 0.9));
  const double period_ns = 1e9 / kStateRateHz;
  std::string latched;
  for (const std::string& topic : at_start) latched += " " + topic;
  std::printf(
      "snapshot: %zu states; first %.1f ms after the start, last %.1f ms before the end; opens with%s\n",
      state_times.size(), static_cast<double>(state_times.front() - start) * 1e-6,
      static_cast<double>(end - state_times.back()) * 1e-6, latched.c_str());
#if defined(__SANITIZE_ADDRESS__)
  const double slack_ns = 2.0 * period_ns + 5e6;
#else
  const double slack_ns = 5e6;
#endif
  EXPECT_LE(static_cast<double>(state_times.front() - start), period_ns + slack_ns);
  EXPECT_LE(static_cast<double>(end - state_times.back()), period_ns + slack_ns);

  ROVER_REQUIRE_NODE_READERS();
  nlohmann::json json;
  const CommandResult read = RunNodeReader("read_mcap.mjs", file, "--last 10", &json);
  ASSERT_EQ(read.exit_code, 0) << read.output.substr(0, 3000);
  EXPECT_TRUE(json["summaryMatches"].get<bool>());
  EXPECT_EQ(json["topics"]["rt/rover/state"]["decoded"].get<std::size_t>(), state_times.size());
}

}  // namespace
}  // namespace rover::testing
