// InfoJson: the keys scripts read from `rover-bridge info --json`.
#include "rover/mcap/info_json.hpp"

#include <gtest/gtest.h>

namespace rover::mcap {
namespace {

TEST(InfoJson, HoldsTheSummaryWithCompressionByName) {
  FileInfo info;
  info.file_size_bytes = 1234;
  info.profile = "ros2";
  info.complete = true;
  info.message_count = 7;
  info.start_time = 10;
  info.end_time = 20;
  info.chunks.resize(2);
  ChannelInfo channel;
  channel.id = 3;
  channel.topic = "rt/rover/state";
  channel.schema_name = "rover::msg::VehicleState";
  channel.message_encoding = "cdr";
  channel.message_count = 7;
  channel.metadata = {{"reliability", "best_effort"}};
  info.channels.push_back(channel);
  info.compression[""] = {1, 100, 100};
  info.compression["zstd"] = {1, 40, 100};
  info.warnings.push_back("a warning");

  const nlohmann::json j = InfoJson(info);
  EXPECT_EQ(j.at("file_size_bytes"), 1234);
  EXPECT_EQ(j.at("profile"), "ros2");
  EXPECT_EQ(j.at("complete"), true);
  EXPECT_EQ(j.at("message_count"), 7);
  EXPECT_EQ(j.at("start_time_ns"), 10);
  EXPECT_EQ(j.at("end_time_ns"), 20);
  EXPECT_EQ(j.at("chunk_count"), 2);
  ASSERT_EQ(j.at("channels").size(), 1u);
  EXPECT_EQ(j.at("channels")[0].at("topic"), "rt/rover/state");
  EXPECT_EQ(j.at("channels")[0].at("metadata").at("reliability"), "best_effort");
  EXPECT_EQ(j.at("compression").at("none").at("compressed_bytes"), 100);
  EXPECT_EQ(j.at("compression").at("zstd").at("compressed_bytes"), 40);
  EXPECT_EQ(j.at("warnings")[0], "a warning");
}

}  // namespace
}  // namespace rover::mcap
