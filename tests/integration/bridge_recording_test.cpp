// rover-bridge recording the running vehicle (separate processes, a private domain):
//  1. Split recording: every file opens on its own, with rt/rover/description (a
//     transient-local topic published once) written first.
//  2. `record --profile ros2`: the file is what rosbag2 writes (ROS names and types,
//     ros2idl schemas, offered_qos_profiles); Foxglove's ROS 2 decoders (Node,
//     tests/interop/mcap_reader/read_ros2.mjs) decode /rover/state field by field as the
//     vehicle published it, and /cmd_vel as the test published it; `play` publishes the
//     ros2 recording back on DDS.
#include <signal.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <map>

#include "geometry_msgsPubSubTypes.h"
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

}  // namespace
}  // namespace rover::testing
