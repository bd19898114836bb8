// rover-bridge end to end: record a publisher run, read it back (own reader and the
// independent Node reader), play it to a subscriber, recover after kill -9, and
// malformed inputs to every file-reading subcommand.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "bridge_test_support.hpp"
#include "bridge_test_values.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/mcap/reader.hpp"
#include "rover/mcap/writer.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::bridge_test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

const rover::mcap::Channel* FindChannel(const rover::mcap::Reader& reader, const std::string& topic) {
  for (const auto& [id, channel] : reader.channels()) {
    if (channel.topic == topic) return &channel;
  }
  return nullptr;
}

std::int64_t WallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// --- 1. round trip through the project's reader --------------------------------------
TEST(BridgeRecord, RecordsPublisherRunWithExactCountsSchemasAndQos) {
  PublisherRun run;
  run.count = 200;
  run.rate_hz = 100.0;
  run.estop = true;
  run.unknown = true;
  RecordingResult rec;
  const std::int64_t before_ns = WallNowNs();
  ASSERT_TRUE(RecordPublisherRun(run, &rec));
  const std::int64_t after_ns = WallNowNs();

  rover::mcap::Reader reader;
  ASSERT_TRUE(reader.Open(rec.path).ok());
  EXPECT_TRUE(reader.complete());
  EXPECT_TRUE(reader.used_summary());
  EXPECT_TRUE(reader.warnings().empty());
  EXPECT_TRUE(reader.Verify().ok());

  // VehicleState: every sample, omgidl schema with the scoped name, the QoS it had.
  const auto* state = FindChannel(reader, "rt/rover/state");
  ASSERT_NE(state, nullptr) << rec.recorder_log;
  EXPECT_EQ(state->message_encoding, "cdr");
  EXPECT_EQ(reader.statistics().channel_message_counts.at(state->id), 200u);
  const auto& schema = reader.schemas().at(state->schema_id);
  EXPECT_EQ(schema.name, "rover::msg::VehicleState");
  EXPECT_EQ(schema.encoding, "omgidl");
  EXPECT_NE(schema.data.find("struct VehicleState"), std::string::npos);
  EXPECT_EQ(schema.data.find("#include"), std::string::npos);
  EXPECT_EQ(state->metadata.at("reliability"), "reliable");
  EXPECT_EQ(state->metadata.at("durability"), "volatile");
  EXPECT_EQ(state->metadata.at("type_name"), "rover::msg::VehicleState");
  EXPECT_EQ(state->metadata.at("topic_kind"), "keyed");

  // The e-stop was published before the recorder started: transient local delivered it.
  const auto* estop = FindChannel(reader, "rt/rover/estop");
  ASSERT_NE(estop, nullptr) << rec.recorder_log;
  EXPECT_EQ(reader.statistics().channel_message_counts.at(estop->id), 1u);
  EXPECT_EQ(reader.schemas().at(estop->schema_id).name, "rover::msg::EmergencyStop");
  EXPECT_EQ(estop->metadata.at("durability"), "transient_local");
  EXPECT_EQ(estop->metadata.at("reliability"), "reliable");

  // The type the contract does not know: recorded schema-less, bytes intact.
  const auto* unknown = FindChannel(reader, kUnknownTopic);
  ASSERT_NE(unknown, nullptr) << rec.recorder_log;
  EXPECT_EQ(unknown->schema_id, 0);
  EXPECT_EQ(unknown->metadata.at("type_name"), kUnknownType);
  EXPECT_EQ(unknown->metadata.at("topic_kind"), "no_key");
  EXPECT_EQ(reader.statistics().channel_message_counts.at(unknown->id), 20u);  // one per 10 states
  std::vector<std::uint64_t> unknown_seqs;
  rover::mcap::ReadMessagesOptions only_unknown;
  only_unknown.topics = {kUnknownTopic};
  ASSERT_TRUE(reader
                  .ReadMessages(only_unknown,
                                [&](const rover::mcap::MessageView& v) {
                                  EXPECT_EQ(v.message.data_size, 12u);  // encapsulation + uint64
                                  std::uint64_t seq = 0;
                                  std::memcpy(&seq, v.message.data + 4, sizeof(seq));
                                  unknown_seqs.push_back(seq);
                                  return true;
                                })
                  .ok());
  ASSERT_EQ(unknown_seqs.size(), 20u);
  for (std::size_t i = 0; i < unknown_seqs.size(); ++i) EXPECT_EQ(unknown_seqs[i], 10 * (i + 1));

  // Payloads decode with the generated type; times are plausible: publish_time is the
  // sample's source timestamp (taken just after stamp_ns), log_time the reception.
  auto states = ReadStates(rec.path);
  ASSERT_EQ(states.size(), 200u);
  // By seq: log_time is the reception time, and a sample the reliable protocol had to
  // repair arrives after later ones.
  std::sort(states.begin(), states.end(),
            [](const StateMessage& a, const StateMessage& b) { return a.state.seq() < b.state.seq(); });
  for (std::size_t i = 0; i < states.size(); ++i) {
    const auto& m = states[i];
    EXPECT_EQ(m.state.seq(), i + 1);
    EXPECT_EQ(m.state.vehicle_id(), kVehicleId);
    EXPECT_DOUBLE_EQ(m.state.sigma(), Sigma(i + 1));
    const auto stamp = static_cast<std::uint64_t>(m.state.stamp_ns());
    EXPECT_GE(m.publish_time, stamp);
    EXPECT_LT(m.publish_time - stamp, 1'000'000'000u);  // within 1 s of the stamp (same host)
    EXPECT_GE(m.log_time, m.publish_time);
    EXPECT_LT(m.log_time - m.publish_time, 5'000'000'000u);
    EXPECT_GE(m.log_time, static_cast<std::uint64_t>(before_ns));
    EXPECT_LE(m.log_time, static_cast<std::uint64_t>(after_ns));
  }
  EXPECT_NE(rec.recorder_log.find("lost 0;"), std::string::npos) << rec.recorder_log;

  // `info` prints it and exits 0 for a complete file.
  const auto info = RunCommand({ROVER_BRIDGE_EXE, "info", rec.path});
  EXPECT_EQ(info.exit_code, 0) << info.log;
  EXPECT_NE(info.log.find("rt/rover/state"), std::string::npos) << info.log;
  const auto info_json = RunCommand({ROVER_BRIDGE_EXE, "info", rec.path, "--json"});
  EXPECT_EQ(info_json.exit_code, 0) << info_json.log;
  EXPECT_NE(info_json.log.find("\"message_count\": 221"), std::string::npos) << info_json.log;
}

TEST(BridgeRecord, SplitsByDurationIntoNumberedFilesAndAppliesTopicFilters) {
  PublisherRun run;
  run.count = 300;
  run.rate_hz = 100.0;  // 3 s -> three or four 1 s files
  run.estop = true;     // excluded below
  run.recorder_args = {"--split-duration", "1",   "--topic", "rt/rover/*", "--exclude", "rt/rover/estop",
                       "--compression",    "none"};
  RecordingResult rec;
  ASSERT_TRUE(RecordPublisherRun(run, &rec));
  const std::string stem = rec.path.substr(0, rec.path.size() - std::string(".mcap").size());
  std::uint64_t total = 0;
  std::size_t files = 0;
  for (; files < 10; ++files) {
    char suffix[16];
    std::snprintf(suffix, sizeof(suffix), "_%03zu.mcap", files);
    if (!fs::exists(stem + suffix)) break;
    rover::mcap::Reader reader;
    ASSERT_TRUE(reader.Open(stem + suffix).ok()) << stem + suffix;
    EXPECT_TRUE(reader.complete());
    EXPECT_EQ(FindChannel(reader, "rt/rover/estop"), nullptr);
    const auto* state = FindChannel(reader, "rt/rover/state");
    ASSERT_NE(state, nullptr);
    total += reader.statistics().channel_message_counts.at(state->id);
    // Each file spans at most the split duration (+ one 10 ms period).
    EXPECT_LE(reader.statistics().message_end_time - reader.statistics().message_start_time, 1'010'000'000u);
  }
  EXPECT_GE(files, 3u) << rec.recorder_log;
  EXPECT_EQ(total, 300u) << rec.recorder_log;
  EXPECT_NE(rec.recorder_log.find("not recording rt/rover/estop"), std::string::npos) << rec.recorder_log;
}

// --- 2. the independent reader ------------------------------------------------------
TEST(BridgeRecord, NodeReaderDecodesRecordedVehicleStateFields) {
  if (!HaveNodeReader()) {
    GTEST_SKIP() << "node_modules missing in " << ROVER_MCAP_NODE_READER_DIR
                 << ": run `npm ci --prefix tests/interop/mcap_reader`";
  }
  PublisherRun run;
  run.count = 60;
  run.rate_hz = 100.0;
  run.unknown = true;
  run.recorder_args = {"--compression", "lz4"};
  RecordingResult rec;
  ASSERT_TRUE(RecordPublisherRun(run, &rec));

  nlohmann::json json;
  ASSERT_NO_FATAL_FAILURE(ReadWithNode(rec.path, 60, &json));
  EXPECT_TRUE(json["summaryMatches"].get<bool>());
  EXPECT_EQ(json["messagesRead"].get<int>(), 66);  // 60 states + 6 unknown
  const auto& topic = json["topics"]["rt/rover/state"];
  EXPECT_EQ(topic["schemaName"].get<std::string>(), "rover::msg::VehicleState");
  EXPECT_EQ(topic["schemaEncoding"].get<std::string>(), "omgidl");
  EXPECT_EQ(topic["messageEncoding"].get<std::string>(), "cdr");
  EXPECT_EQ(topic["metadata"]["reliability"].get<std::string>(), "reliable");
  EXPECT_EQ(topic["decoded"].get<int>(), 60);
  EXPECT_EQ(json["topics"][kUnknownTopic]["schemaEncoding"].get<std::string>(), "");
  const auto& messages = topic["lastMessages"];
  ASSERT_EQ(messages.size(), 60u);
  for (std::size_t i = 0; i < messages.size(); ++i) {
    const std::uint64_t seq = i + 1;
    const auto& v = messages[i]["message"];
    EXPECT_EQ(v["seq"].get<std::string>(), std::to_string(seq));
    EXPECT_EQ(v["vehicle_id"].get<std::string>(), kVehicleId);
    EXPECT_EQ(v["mode_detail"].get<std::string>(), ModeDetail(seq));
    EXPECT_EQ(v["mode"].get<int>(), static_cast<int>(rover::msg::VehicleMode::MODE_DRIVING));
    EXPECT_DOUBLE_EQ(v["sigma"].get<double>(), Sigma(seq));
    EXPECT_DOUBLE_EQ(v["commanded_twist"]["linear_mps"]["x"].get<double>(), LinearX(seq));
    for (std::size_t k = 0; k < 6; ++k) {
      EXPECT_DOUBLE_EQ(v["wheel_rate_command_radps"][k].get<double>(), WheelRate(seq, k));
    }
    EXPECT_EQ(v["command_source"].get<std::string>(), "rover/cmd");
  }
}

// --- 3. play reproduces sequence and spacing -----------------------------------------
struct Received {
  std::mutex mutex;
  std::vector<std::uint64_t> seqs;
  std::vector<double> times_s;  // steady clock at reception
  std::size_t size() {
    std::lock_guard<std::mutex> lock(mutex);
    return seqs.size();
  }
};

// Plays `path` (state topic only) to a subscriber in this process; fills `received`.
void PlayTo(const std::string& path, const std::vector<std::string>& extra, Received* received,
            std::size_t expect) {
  const int domain = rover::testing::FreshDomainId();
  rover::dds::ParticipantOptions options;
  options.domain_id = domain;
  options.name = "bridge_test_subscriber";
  auto participant_created = rover::dds::Participant::Create(options);
  ASSERT_TRUE(participant_created.ok()) << participant_created.status().message();
  auto participant = std::move(participant_created).value();
  const rover::topics::TopicSpec spec{
      "rt/rover/state",
      "rover::msg::VehicleState",
      {rover::topics::Reliability::kReliable, rover::topics::Durability::kVolatile, 1000, 0.0}};
  auto reader_created = rover::dds::Reader<rover::msg::VehicleStatePubSubType>::Create(
      *participant, spec, [received](const rover::msg::VehicleState& s, const rover::dds::SampleMeta&) {
        const double t =
            std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
        std::lock_guard<std::mutex> lock(received->mutex);
        received->seqs.push_back(s.seq());
        received->times_s.push_back(t);
      });
  ASSERT_TRUE(reader_created.ok()) << reader_created.status().message();
  auto reader = std::move(reader_created).value();
  std::vector<std::string> argv = {ROVER_BRIDGE_EXE,
                                   "play",
                                   path,
                                   "--domain",
                                   std::to_string(domain),
                                   "--topic",
                                   "rt/rover/state",
                                   "--wait-subscribers",
                                   "1",
                                   "--wait-timeout",
                                   "20"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const auto play = RunCommand(argv, 60s);
  ASSERT_EQ(play.exit_code, 0) << play.log;
  EXPECT_NE(play.log.find("play summary"), std::string::npos) << play.log;
  EXPECT_TRUE(rover::testing::WaitUntil([&] { return received->size() >= expect; }, 10s)) << play.log;
}

TEST(BridgePlay, ReproducesSequenceAndSpacing) {
  PublisherRun run;
  run.count = 100;
  run.rate_hz = 50.0;  // 2 s, 20 ms spacing
  RecordingResult rec;
  ASSERT_TRUE(RecordPublisherRun(run, &rec));
  const auto recorded = ReadStates(rec.path);
  ASSERT_EQ(recorded.size(), 100u);
  std::vector<double> recorded_s;
  for (const auto& m : recorded) recorded_s.push_back(static_cast<double>(m.log_time) * 1e-9);
  const double recorded_span = recorded_s.back() - recorded_s.front();
  const double recorded_median = MedianSpacing(recorded_s);

  for (const double rate : {1.0, 2.0}) {
    SCOPED_TRACE("rate " + std::to_string(rate));
    Received received;
    PlayTo(rec.path, {"--rate", std::to_string(rate)}, &received, 100);
    std::lock_guard<std::mutex> lock(received.mutex);
    // Order and content exact (reliable replay of a reliable recording).
    ASSERT_EQ(received.seqs.size(), 100u);
    for (std::size_t i = 0; i < received.seqs.size(); ++i) EXPECT_EQ(received.seqs[i], i + 1);
    // Spacing: generous tolerances because two schedulers sit between recording and
    // replay (a loaded 2-core CI box): total span within 20 %, median spacing within 50 %.
    const double played_span = received.times_s.back() - received.times_s.front();
    EXPECT_NEAR(played_span, recorded_span / rate, 0.2 * recorded_span / rate);
    EXPECT_NEAR(MedianSpacing(received.times_s), recorded_median / rate, 0.5 * recorded_median / rate);
  }
}

// --- 4. kill -9 of the recorder, then recover -------------------------------------------
TEST(BridgeRecover, KillNineLosesAtMostTheFlushInterval) {
  const int domain = rover::testing::FreshDomainId();
  const std::string path = TempPath("killed.mcap");
  const std::string recovered = TempPath("recovered.mcap");
  constexpr double kRateHz = 200.0;
  constexpr double kFlushS = 0.5;
  rover::testing::ProcessOptions recorder_options;
  recorder_options.log_path = TempPath("recorder.log");
  auto recorder =
      rover::testing::Process::Start({ROVER_BRIDGE_EXE, "record", "--domain", std::to_string(domain), "-o",
                                      path, "--flush-interval", "0.5", "--progress-interval", "1"},
                                     recorder_options);
  ASSERT_NE(recorder, nullptr);
  auto publisher =
      rover::testing::Process::Start({ROVER_BRIDGE_PUBLISHER, "--domain", std::to_string(domain), "--count",
                                      "100000", "--rate", "200", "--reliable", "--keep-all"});
  ASSERT_NE(publisher, nullptr);
  ASSERT_TRUE(rover::testing::WaitUntil(
      [&] { return rover::testing::ReadFile(publisher->log_path()).find("matched") != std::string::npos; },
      30s))
      << publisher->LogTail();
  // Let it record a few flush intervals' worth, then kill it without warning.
  std::this_thread::sleep_for(3s);
  const std::int64_t kill_ns = WallNowNs();
  recorder->Signal(SIGKILL);
  ASSERT_EQ(recorder->Wait(10s), 128 + SIGKILL);
  publisher->Stop();

  // The killed file is incomplete: info says so (exit 1); recover rebuilds it.
  const auto info = RunCommand({ROVER_BRIDGE_EXE, "info", path});
  EXPECT_EQ(info.exit_code, 1) << info.log;
  EXPECT_NE(info.log.find("incomplete"), std::string::npos) << info.log;
  const auto rec = RunCommand({ROVER_BRIDGE_EXE, "recover", path, "-o", recovered});
  ASSERT_EQ(rec.exit_code, 0) << rec.log;
  EXPECT_NE(rec.log.find("recovered"), std::string::npos) << rec.log;

  rover::mcap::Reader reader;
  ASSERT_TRUE(reader.Open(recovered).ok());
  EXPECT_TRUE(reader.complete());
  EXPECT_TRUE(reader.Verify().ok());
  auto states = ReadStates(recovered);
  ASSERT_GT(states.size(), 100u);  // ~3 s at 200 Hz were recorded, minus the tail
  std::sort(states.begin(), states.end(),
            [](const StateMessage& a, const StateMessage& b) { return a.state.seq() < b.state.seq(); });
  for (std::size_t i = 0; i < states.size(); ++i) ASSERT_EQ(states[i].state.seq(), i + 1);  // no holes
  std::uint64_t last_publish_time = 0;
  for (const auto& m : states) last_publish_time = std::max(last_publish_time, m.publish_time);
  // What the publisher had sent when the recorder died, from its own stamps and rate.
  const double first_stamp_s = static_cast<double>(states.front().state.stamp_ns()) * 1e-9;
  const double sent = 1.0 + (static_cast<double>(kill_ns) * 1e-9 - first_stamp_s) * kRateHz;
  const double lost = sent - static_cast<double>(states.size());
  // At most one flush interval is lost; 0.25 s of slack for the writer thread and the
  // DDS path (samples in flight are not yet "received").
  EXPECT_LE(lost, (kFlushS + 0.25) * kRateHz) << "sent " << sent << " recovered " << states.size();
  EXPECT_GE(lost, -2.0);  // never more than was sent (rounding)
  const double tail_s = static_cast<double>(kill_ns) * 1e-9 - static_cast<double>(last_publish_time) * 1e-9;
  EXPECT_LE(tail_s, kFlushS + 0.25);
}

// --- 5. malformed inputs ------------------------------------------------------------------
std::string WriteSmallRecording() {
  const std::string path = TempPath("small.mcap");
  rover::mcap::Writer writer;
  rover::mcap::WriterOptions options;
  options.compression = rover::mcap::Compression::kNone;
  options.chunk_size_bytes = 512;
  EXPECT_TRUE(writer.Open(path, options).ok());
  const auto channel = writer.AddChannel(
      {0, 0, "rt/rover/state", "cdr", {{"type_name", "rover::msg::VehicleState"}, {"topic_kind", "keyed"}}});
  EXPECT_TRUE(channel.ok());
  rover::msg::VehicleStatePubSubType support;
  for (std::uint64_t i = 1; i <= 50; ++i) {
    auto s = StateSample(i, static_cast<std::int64_t>(1'700'000'000'000'000'000 + i * 10'000'000));
    eprosima::fastrtps::rtps::SerializedPayload_t payload(support.getSerializedSizeProvider(&s)());
    EXPECT_TRUE(support.serialize(&s, &payload));
    const auto t = static_cast<rover::mcap::Timestamp>(s.stamp_ns());
    EXPECT_TRUE(writer
                    .Write({channel.value(), static_cast<std::uint32_t>(i), t, t,
                            reinterpret_cast<const std::byte*>(payload.data), payload.length})
                    .ok());
  }
  EXPECT_TRUE(writer.Close().ok());
  return path;
}

std::vector<char> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteBytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Runs rover-bridge with `args`: it must exit with `exit_code` (a crash would be 128 +
// signal) and say `says` (in any case when `ignore_case`).
void ExpectExitsWith(const std::vector<std::string>& args, int exit_code, const std::string& says,
                     bool ignore_case) {
  std::vector<std::string> argv = {ROVER_BRIDGE_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  std::string joined;
  for (const auto& a : args) joined += a + " ";
  SCOPED_TRACE(joined);
  const auto result = RunCommand(argv, 30s);
  ASSERT_TRUE(result.exit_code.has_value()) << "hung: " << result.log;
  EXPECT_EQ(*result.exit_code, exit_code) << result.log;
  const auto lowered = [ignore_case](std::string text) {
    if (ignore_case) {
      std::transform(text.begin(), text.end(), text.begin(),
                     [](unsigned char ch) { return std::tolower(ch); });
    }
    return text;
  };
  EXPECT_NE(lowered(result.log).find(lowered(says)), std::string::npos) << result.log;
}

TEST(BridgeMalformed, MissingRandomTruncatedAndCorruptFilesGiveClearErrors) {
  const std::string good = WriteSmallRecording();
  const auto bytes = ReadBytes(good);
  ASSERT_GT(bytes.size(), 2000u);

  const std::string missing = TempPath("does-not-exist.mcap");
  const std::string random = TempPath("random.mcap");
  {
    std::mt19937 rng(1234);  // seeded: the same garbage every run
    std::vector<char> noise(4096);
    for (auto& c : noise) c = static_cast<char>(rng() & 0xFF);
    WriteBytes(random, noise);
  }
  const std::string empty = TempPath("empty.mcap");
  WriteBytes(empty, {});
  const std::string truncated = TempPath("truncated.mcap");
  WriteBytes(truncated,
             std::vector<char>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(bytes.size() / 2)));
  const std::string corrupt = TempPath("bitflip.mcap");
  {
    auto flipped = bytes;
    flipped[200] = static_cast<char>(flipped[200] ^ 0x40);  // inside the first chunk's records
    WriteBytes(corrupt, flipped);
  }
  const std::string domain = std::to_string(rover::testing::FreshDomainId());

  struct Case {
    std::vector<std::string> argv;
    int exit_code;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"info", missing}, 1, "No such file"},
      {{"recover", missing}, 1, "No such file"},
      {{"play", missing, "--domain", domain}, 1, "No such file"},
      {{"info", random}, 1, "not an MCAP file"},
      {{"recover", random, "-o", TempPath("out.mcap")}, 1, "not an MCAP file"},
      {{"play", random, "--domain", domain}, 1, "not an MCAP file"},
      {{"info", empty}, 1, "cannot read"},
      {{"recover", empty, "-o", TempPath("out.mcap")}, 1, "cannot recover"},
      {{"play", empty, "--domain", domain}, 1, "cannot read"},
      {{"info", truncated}, 1, "incomplete"},
      {{"play", truncated, "--domain", domain}, 1, "recover"},
      {{"play", corrupt, "--domain", domain, "--rate", "100"}, 1, "crc"},
      // usage errors
      {{}, 2, "subcommand"},
      {{"play"}, 2, "file"},
      {{"record", "--compression", "brotli"}, 2, "brotli"},
      {{"frobnicate"}, 2, "frobnicate"},
      {{"recover", good, "-o", good}, 2, "differ"},
  };
  for (const auto& c : cases) ExpectExitsWith(c.argv, c.exit_code, c.says, /*ignore_case=*/true);

  // A truncated recording is what recover is for: it keeps the intact chunks.
  const std::string recovered = TempPath("truncated-recovered.mcap");
  const auto rec = RunCommand({ROVER_BRIDGE_EXE, "recover", truncated, "-o", recovered});
  ASSERT_EQ(rec.exit_code, 0) << rec.log;
  const auto states = ReadStates(recovered);
  EXPECT_GT(states.size(), 5u);
  EXPECT_LT(states.size(), 50u);
  for (std::size_t i = 0; i < states.size(); ++i) EXPECT_EQ(states[i].state.seq(), i + 1);
  const auto info = RunCommand({ROVER_BRIDGE_EXE, "info", recovered});
  EXPECT_EQ(info.exit_code, 0) << info.log;
}

// --- 6. cut, filter, merge ---------------------------------------------------------------
// The messages of one topic of a file, in log-time order.
std::vector<rover::mcap::Timestamp> LogTimes(const std::string& path, const std::string& topic) {
  rover::mcap::Reader reader;
  EXPECT_TRUE(reader.Open(path).ok()) << path;
  EXPECT_TRUE(reader.complete()) << path;
  rover::mcap::ReadMessagesOptions options;
  options.topics = {topic};
  std::vector<rover::mcap::Timestamp> times;
  EXPECT_TRUE(reader
                  .ReadMessages(options,
                                [&](const rover::mcap::MessageView& v) {
                                  times.push_back(v.message.log_time);
                                  return true;
                                })
                  .ok());
  return times;
}

// Plays the e-stop topic of `path` to a subscriber of this process; the e-stops it got.
std::size_t PlayedEstops(const std::string& path) {
  const int domain = rover::testing::FreshDomainId();
  rover::dds::ParticipantOptions options;
  options.domain_id = domain;
  options.name = "bridge_test_estop_subscriber";
  auto participant = rover::dds::Participant::Create(options);
  EXPECT_TRUE(participant.ok()) << participant.status().message();
  if (!participant.ok()) return 0;
  std::atomic<std::size_t> received{0};
  auto reader = rover::dds::Reader<rover::msg::EmergencyStopPubSubType>::Create(
      **participant, rover::topics::kEstop,
      [&received](const rover::msg::EmergencyStop&, const rover::dds::SampleMeta&) { ++received; });
  EXPECT_TRUE(reader.ok()) << reader.status().message();
  const auto play = RunCommand({ROVER_BRIDGE_EXE, "play", path, "--domain", std::to_string(domain), "--topic",
                                "rt/rover/estop", "--wait-subscribers", "1", "--wait-timeout", "20"},
                               60s);
  EXPECT_EQ(play.exit_code, 0) << play.log;
  EXPECT_TRUE(rover::testing::WaitUntil([&] { return received.load() >= 1; }, 10s)) << play.log;
  return received.load();
}

// A recording split in 1 s files merges back into one file with every message; a cut of
// it from 1 s on starts with the e-stop published before the recording began (latched)
// and plays it back; a filter keeps the topics chosen; @mcap/core's indexed reader
// opens all three with a consistent summary.
TEST(BridgeFileTools, SplitFilesMergeBackAndCutsAndFiltersOpenInTheOfficialReader) {
  if (!HaveNodeReader()) GTEST_SKIP() << "node_modules missing in " << ROVER_MCAP_NODE_READER_DIR;
  PublisherRun run;
  run.count = 200;
  run.rate_hz = 100.0;  // 2 s -> two or three 1 s files
  run.estop = true;
  run.unknown = true;
  run.recorder_args = {"--split-duration", "1"};
  RecordingResult rec;
  ASSERT_TRUE(RecordPublisherRun(run, &rec));
  const std::string stem = rec.path.substr(0, rec.path.size() - std::string(".mcap").size());
  std::vector<std::string> merge = {ROVER_BRIDGE_EXE, "merge"};
  for (std::size_t i = 0; i < 10; ++i) {
    char suffix[16];
    std::snprintf(suffix, sizeof(suffix), "_%03zu.mcap", i);
    if (fs::exists(stem + suffix)) merge.push_back(stem + suffix);
  }
  ASSERT_GE(merge.size(), 4u) << rec.recorder_log;  // two or more files
  const std::string merged = TempPath("merged.mcap");
  merge.insert(merge.end(), {"-o", merged});
  const auto merge_run = RunCommand(merge);
  ASSERT_EQ(merge_run.exit_code, 0) << merge_run.log;
  // Every split file after the first starts with the recorder's copy of the e-stop.
  EXPECT_NE(merge_run.log.find(std::to_string(merge.size() - 5) + " repeated latched samples written once"),
            std::string::npos)
      << merge_run.log;
  nlohmann::json json;
  ASSERT_NO_FATAL_FAILURE(ReadWithNode(merged, 0, &json));
  EXPECT_TRUE(json["summaryMatches"].get<bool>());
  EXPECT_EQ(json["messagesRead"].get<int>(), 221);  // 200 states, 20 unknown, 1 e-stop
  EXPECT_EQ(json["topics"]["rt/rover/state"]["decoded"].get<int>(), 200);
  EXPECT_EQ(json["topics"].size(), 3u);  // one channel per topic across the files
  const auto states = LogTimes(merged, "rt/rover/state");
  ASSERT_EQ(states.size(), 200u);
  EXPECT_TRUE(std::is_sorted(states.begin(), states.end()));

  const std::string cut = TempPath("cut.mcap");
  const auto cut_run = RunCommand({ROVER_BRIDGE_EXE, "cut", merged, "--from", "1", "-o", cut});
  ASSERT_EQ(cut_run.exit_code, 0) << cut_run.log;
  EXPECT_NE(cut_run.log.find("1 latched repeated"), std::string::npos) << cut_run.log;
  rover::mcap::Reader merged_reader;
  ASSERT_TRUE(merged_reader.Open(merged).ok());
  const rover::mcap::Timestamp start = merged_reader.statistics().message_start_time + 1'000'000'000;
  const auto cut_estops = LogTimes(cut, "rt/rover/estop");
  ASSERT_EQ(cut_estops.size(), 1u);
  EXPECT_EQ(cut_estops.front(), start);
  const auto cut_states = LogTimes(cut, "rt/rover/state");
  EXPECT_EQ(cut_states, std::vector<rover::mcap::Timestamp>(
                            std::lower_bound(states.begin(), states.end(), start), states.end()));
  ASSERT_NO_FATAL_FAILURE(ReadWithNode(cut, 0, &json));
  EXPECT_TRUE(json["summaryMatches"].get<bool>());
  EXPECT_EQ(json["topics"]["rt/rover/estop"]["decoded"].get<int>(), 1);
  EXPECT_EQ(RunCommand({ROVER_BRIDGE_EXE, "info", cut}).exit_code, 0);
  EXPECT_EQ(PlayedEstops(cut), 1u);

  const std::string filtered = TempPath("filtered.mcap");
  const auto filter_run = RunCommand({ROVER_BRIDGE_EXE, "filter", merged, "--regex", "rt/.*", "--exclude",
                                      "rt/rover/estop", "-o", filtered});
  ASSERT_EQ(filter_run.exit_code, 0) << filter_run.log;
  ASSERT_NO_FATAL_FAILURE(ReadWithNode(filtered, 0, &json));
  EXPECT_TRUE(json["summaryMatches"].get<bool>());
  EXPECT_EQ(json["messagesRead"].get<int>(), 220);
  EXPECT_EQ(json["topics"].size(), 2u);
  EXPECT_EQ(json["topics"].count("rt/rover/estop"), 0u);

  // Usage errors: nothing written.
  for (const std::vector<std::string>& argv : std::vector<std::vector<std::string>>{
           {"cut", merged, "-o", TempPath("x.mcap")},
           {"filter", merged, "-o", TempPath("x.mcap")},
           {"merge", merged, "-o", TempPath("x.mcap")},
           {"cut", merged, "--from", "2", "--to", "1", "-o", TempPath("x.mcap")},
           {"filter", merged, "--regex", "(", "-o", TempPath("x.mcap")},
           {"cut", merged, "--from", "1", "-o", merged}}) {
    std::vector<std::string> full = {ROVER_BRIDGE_EXE};
    full.insert(full.end(), argv.begin(), argv.end());
    const auto result = RunCommand(full);
    EXPECT_EQ(result.exit_code, 2) << argv[0] << ": " << result.log;
  }
  EXPECT_FALSE(fs::exists(TempPath("x.mcap")));
  EXPECT_EQ(LogTimes(merged, "rt/rover/state").size(), 200u);
}

// Each subcommand refuses an option that would do nothing, before anything starts: the
// live server's options in record without --live, a scene rate without the scene, a
// wait timeout without a wait, a transport option beside a profile that sets the
// transports, --interface or --peer without --network udp; info and recover take no
// DDS option at all.
TEST(BridgeOptions, AnOptionThatWouldDoNothingIsAUsageErrorInEverySubcommand) {
  const std::string good = WriteSmallRecording();
  const std::string secure_profile = TempPath("secure_profile.xml");
  std::ofstream(secure_profile) << "<dds><profiles><participant profile_name=\"p\"><rtps><propertiesPolicy>"
                                   "<properties><property><name>dds.sec.auth.plugin</name>"
                                   "<value>builtin.PKI-DH</value></property></properties>"
                                   "</propertiesPolicy></rtps></participant></profiles></dds>\n";
  const std::string domain = std::to_string(rover::testing::FreshDomainId());
  struct Case {
    std::vector<std::string> argv;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"record", "--scene", "--domain", domain}, "--scene requires --live"},
      {{"record", "--port", "0", "--domain", domain}, "--port requires --live"},
      {{"record", "--allow-publish", "rt/cmd_vel", "--domain", domain}, "--allow-publish requires --live"},
      {{"record", "--live", "--scene-rate", "5", "--domain", domain}, "--scene-rate requires --scene"},
      {{"record", "--peer", "127.0.0.1", "--domain", domain}, "applies only with --network udp"},
      {{"record", "--snapshot-after", "5", "--domain", domain},
       "--snapshot-after requires --snapshot-duration"},
      {{"record", "--snapshot-on", "estop", "--domain", domain},
       "--snapshot-on requires --snapshot-duration"},
      {{"record", "--snapshot-duration", "10", "--split-duration", "5", "--domain", domain},
       "--split-duration: applies to the continuous recording"},
      {{"record", "--snapshot-duration", "10", "--snapshot-on", "estop,tipover", "--domain", domain},
       "unknown snapshot trigger 'tipover'"},
      {{"record", "--snapshot-duration", "10", "--snapshot-max-bytes", "lots", "--domain", domain},
       "--snapshot-max-bytes"},
      {{"snapshot", "--domain", domain, "--timeout", "0"}, "--timeout"},
      {{"record", "--snapshot-duration", "10", "--snapshot-dir", good + "/under-a-file", "--domain", domain},
       "cannot create the snapshot directory"},
      // Security is never turned off by an empty value, nor set behind the checks' back.
      {{"live", "--security-keystore", "", "--domain", domain}, "--security-keystore: is empty"},
      {{"record", "--dds-profile", secure_profile, "--domain", domain}, "sets dds.sec.* properties"},
      {{"play", good, "--wait-timeout", "5", "--domain", domain},
       "--wait-timeout requires --wait-subscribers"},
      {{"play", good, "--dds-profile-name", "x", "--domain", domain},
       "--dds-profile-name requires --dds-profile"},
      {{"play", good, "--dds-profile", good, "--no-shm", "--domain", domain},
       "--no-shm excludes --dds-profile"},
      {{"live", "--no-scene", "--scene-rate", "5", "--domain", domain},
       "--scene-rate: applies only with the scene"},
      {{"live", "--interface", "127.0.0.1", "--domain", domain},
       "--interface: applies only with --network udp"},
      {{"live", "--dds-profile", good, "--network", "udp", "--domain", domain},
       "--network excludes --dds-profile"},
      {{"info", good, "--domain", domain}, "--domain"},
      {{"recover", good, "-o", TempPath("unused.mcap"), "--topic", "rt/rover/state"}, "--topic"},
  };
  for (const auto& c : cases) ExpectExitsWith(c.argv, 2, c.says, /*ignore_case=*/false);
  EXPECT_FALSE(std::filesystem::exists(TempPath("unused.mcap")));
}

// ROS 2's keystore variable without ROS_SECURITY_ENABLE=true leaves security off, as
// ROS 2 does, but never without a word.
TEST(BridgeOptions, RosSecurityVariablesThatLeaveSecurityOffAreWarnedAbout) {
  rover::testing::ProcessOptions options;
  options.log_path = TempPath("env_warning.log");
  options.extra_env = {"ROS_SECURITY_KEYSTORE=/nonexistent/keystore"};
  auto p =
      rover::testing::Process::Start({ROVER_BRIDGE_EXE, "snapshot", "--domain",
                                      std::to_string(rover::testing::FreshDomainId()), "--timeout", "0.2"},
                                     options);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->Wait(30s), 1);  // no recorder: the request itself fails, unsecured
  const std::string log = rover::testing::ReadFile(p->log_path());
  EXPECT_NE(
      log.find("warning: ROS_SECURITY_KEYSTORE set but ROS_SECURITY_ENABLE is not true: DDS Security is OFF"),
      std::string::npos)
      << log;
}

}  // namespace
}  // namespace rover::bridge_test
