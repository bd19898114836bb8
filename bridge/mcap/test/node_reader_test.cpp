// Interop: a recording of rover::msg::VehicleState written by rover::mcap (payloads
// serialized by the Fast DDS generated type, schema = the embedded IDL) is opened by
// @mcap/core and decoded by Foxglove's OMG IDL deserializer, field values intact.
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "command.hpp"
#include "rover/idl/schemas.hpp"
#include "rover/mcap/writer.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::mcap {
namespace {

namespace fs = std::filesystem;

using rover::testing::RunCommand;

rover::msg::VehicleState Sample(int i) {
  rover::msg::VehicleState s;
  s.vehicle_id("rover-" + std::to_string(i % 2));
  s.stamp_ns(1'700'000'000'000'000'000LL + i * 20'000'000LL);
  s.seq(static_cast<std::uint64_t>(1000 + i));
  s.mode(rover::msg::VehicleMode::MODE_DRIVING);
  s.mode_detail("driving");
  for (std::size_t k = 0; k < 6; ++k) {
    s.wheel_rate_command_radps()[k] = 0.25 * static_cast<double>(i) + static_cast<double>(k);
    s.wheel_rate_measured_radps()[k] = -0.5 * static_cast<double>(k);
  }
  s.commanded_twist().linear_mps().x(0.1 * i);
  s.command_source("rover/cmd");
  return s;
}

TEST(McapNodeReader, FoxgloveDecodesVehicleStateFieldsAsWritten) {
  const fs::path reader_dir = ROVER_MCAP_NODE_READER_DIR;
  if (!fs::exists(reader_dir / "node_modules" / "@mcap" / "core")) {
    GTEST_SKIP() << "node_modules missing in " << reader_dir
                 << ": run `npm ci --prefix tests/interop/mcap_reader` (scripts/setup.sh)";
  }
  const auto schema = rover::idl::SchemaForType("rover::msg::VehicleState");
  ASSERT_TRUE(schema.has_value());
  const std::string path = ::testing::TempDir() + "mcap_node_reader_vehicle_state.mcap";
  constexpr int kSamples = 40;
  for (const Compression compression : {Compression::kZstd, Compression::kLz4, Compression::kNone}) {
    SCOPED_TRACE(CompressionName(compression));
    {
      Writer writer;
      WriterOptions options;
      options.compression = compression;
      options.chunk_size_bytes = 4096;  // several chunks
      ASSERT_TRUE(writer.Open(path, options).ok());
      const auto schema_id = writer.AddSchema({0, schema->name, schema->encoding, schema->text});
      ASSERT_TRUE(schema_id.ok());
      const auto channel = writer.AddChannel({0,
                                              schema_id.value(),
                                              "rt/rover/state",
                                              "cdr",
                                              {{"reliability", "best_effort"}, {"durability", "volatile"}}});
      ASSERT_TRUE(channel.ok());
      rover::msg::VehicleStatePubSubType support;
      for (int i = 0; i < kSamples; ++i) {
        rover::msg::VehicleState s = Sample(i);
        eprosima::fastrtps::rtps::SerializedPayload_t payload(support.getSerializedSizeProvider(&s)());
        ASSERT_TRUE(support.serialize(&s, &payload));
        const auto t = static_cast<Timestamp>(s.stamp_ns());
        ASSERT_TRUE(writer
                        .Write({channel.value(), static_cast<std::uint32_t>(i), t + 1000, t,
                                reinterpret_cast<const std::byte*>(payload.data), payload.length})
                        .ok());
        if (i == kSamples / 2) {
          ASSERT_TRUE(writer.Flush().ok());
        }
      }
      ASSERT_TRUE(writer.Close().ok());
    }
    const auto result = RunCommand("node '" + (reader_dir / "read_mcap.mjs").string() + "' '" + path +
                                   "' --last " + std::to_string(kSamples) + " 2>&1");
    const std::string& out = result.output;
    ASSERT_EQ(result.exit_code, 0) << out;
    const auto json = nlohmann::json::parse(out, nullptr, false);
    ASSERT_FALSE(json.is_discarded()) << out;
    EXPECT_TRUE(json["summaryMatches"].get<bool>());
    EXPECT_EQ(json["messagesRead"].get<int>(), kSamples);
    EXPECT_EQ(json["summary"]["messageCount"].get<std::string>(), std::to_string(kSamples));
    EXPECT_EQ(json["profile"].get<std::string>(), "");
    const auto& topic = json["topics"]["rt/rover/state"];
    EXPECT_EQ(topic["schemaName"].get<std::string>(), "rover::msg::VehicleState");
    EXPECT_EQ(topic["schemaEncoding"].get<std::string>(), "omgidl");
    EXPECT_EQ(topic["messageEncoding"].get<std::string>(), "cdr");
    EXPECT_EQ(topic["metadata"]["reliability"].get<std::string>(), "best_effort");
    EXPECT_EQ(topic["decoded"].get<int>(), kSamples);
    const auto& messages = topic["lastMessages"];
    ASSERT_EQ(messages.size(), static_cast<std::size_t>(kSamples));
    for (int i = 0; i < kSamples; ++i) {
      const rover::msg::VehicleState expected = Sample(i);
      const auto& m = messages[static_cast<std::size_t>(i)];
      const auto& v = m["message"];
      EXPECT_EQ(m["publishTime"].get<std::string>(), std::to_string(expected.stamp_ns()));
      EXPECT_EQ(v["stamp_ns"].get<std::string>(), std::to_string(expected.stamp_ns()));
      EXPECT_EQ(v["seq"].get<std::string>(), std::to_string(expected.seq()));
      EXPECT_EQ(v["vehicle_id"].get<std::string>(), expected.vehicle_id());
      EXPECT_EQ(v["mode"].get<int>(), static_cast<int>(expected.mode()));
      EXPECT_EQ(v["command_source"].get<std::string>(), expected.command_source());
      EXPECT_DOUBLE_EQ(v["commanded_twist"]["linear_mps"]["x"].get<double>(),
                       expected.commanded_twist().linear_mps().x());
      ASSERT_EQ(v["wheel_rate_command_radps"].size(), 6u);
      for (std::size_t k = 0; k < 6; ++k) {
        // Exact: doubles go through CDR and JSON (shortest round-trip form) unchanged.
        EXPECT_EQ(v["wheel_rate_command_radps"][k].get<double>(), expected.wheel_rate_command_radps()[k]);
        EXPECT_EQ(v["wheel_rate_measured_radps"][k].get<double>(), expected.wheel_rate_measured_radps()[k]);
      }
    }
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace rover::mcap
