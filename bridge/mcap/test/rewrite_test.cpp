// Rewrite: a cut keeps exactly its range and repeats the latched channels' newest
// message at its start; a filter keeps exactly the chosen channels; a merge of a file's
// two halves is the file; a failure leaves nothing at the output.
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>

#include "rover/mcap/rewrite.hpp"
#include "test_files.hpp"

namespace rover::mcap {
namespace {

namespace fs = std::filesystem;

// A message as the output should hold it, whatever channel ids the output assigned.
using Row = std::tuple<std::string, std::uint32_t, Timestamp, Timestamp, std::vector<std::byte>>;

std::string Path(const std::string& name) {
  return ::testing::TempDir() + "mcap_rewrite_" + std::to_string(::getpid()) + "_" + name;
}

std::string WriteFile(const std::string& name, const std::vector<std::byte>& bytes) {
  const std::string path = Path(name);
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return path;
}

std::vector<Row> ReadRows(const std::string& path, Reader* reader) {
  EXPECT_TRUE(reader->Open(path).ok()) << path;
  EXPECT_TRUE(reader->complete()) << path;
  EXPECT_TRUE(reader->Verify().ok()) << path;
  std::vector<Row> rows;
  const Status status = reader->ReadMessages({}, [&](const MessageView& v) {
    rows.emplace_back(v.channel.topic, v.message.sequence, v.message.log_time, v.message.publish_time,
                      std::vector<std::byte>(v.message.data, v.message.data + v.message.data_size));
    return true;
  });
  EXPECT_TRUE(status.ok()) << status.ToString();
  return rows;
}

struct Source {
  std::string path;
  std::vector<Row> rows;  // in log-time order
};

Source MakeSource(const std::string& name, int messages) {
  test::TestFileSpec spec;
  spec.channels = 4;
  spec.messages = messages;
  spec.chunk_size_bytes = 4 * 1024;
  Source source{WriteFile(name, test::MakeTestFile(spec).bytes), {}};
  Reader reader;
  source.rows = ReadRows(source.path, &reader);
  return source;
}

TEST(McapRewrite, ACutKeepsItsRangeAndRepeatsTheLatchedChannelsNewestMessageAtItsStart) {
  const Source source = MakeSource("cut_in.mcap", 2000);
  const Timestamp first = std::get<2>(source.rows.front());
  const Timestamp last = std::get<2>(source.rows.back());
  RewriteOptions options;
  options.start_time = first + (last - first) / 3;
  options.end_time = first + 2 * (last - first) / 3;
  options.latched = [](const Channel& c) { return c.topic == "/topic_2"; };
  const std::string out = Path("cut_out.mcap");
  const auto report = Rewrite({source.path}, out, options);
  ASSERT_TRUE(report.ok()) << report.status().ToString();

  std::vector<Row> expected;
  const Row* newest_latched = nullptr;
  for (const Row& row : source.rows) {
    const Timestamp t = std::get<2>(row);
    if (t < options.start_time && std::get<0>(row) == "/topic_2") newest_latched = &row;
    if (t >= options.start_time && t <= options.end_time) expected.push_back(row);
  }
  ASSERT_NE(newest_latched, nullptr);
  Row repeated = *newest_latched;
  std::get<2>(repeated) = options.start_time;  // at the cut's start, publish time as recorded
  expected.insert(expected.begin(), repeated);

  Reader reader;
  EXPECT_EQ(ReadRows(out, &reader), expected);
  EXPECT_EQ(report->latched_repeated, 1u);
  EXPECT_EQ(report->messages_written, expected.size());
  EXPECT_EQ(reader.statistics().message_count, expected.size());
  EXPECT_EQ(report->first_log_time, options.start_time);
  EXPECT_EQ(reader.channels().size(), 4u);
}

TEST(McapRewrite, AFilterKeepsExactlyTheChosenChannelsAndTheirSchemas) {
  const Source source = MakeSource("filter_in.mcap", 1000);
  RewriteOptions options;
  options.keep = [](const Channel& c) { return c.topic == "/topic_1" || c.topic == "/topic_3"; };
  const std::string out = Path("filter_out.mcap");
  const auto report = Rewrite({source.path}, out, options);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  std::vector<Row> expected;
  for (const Row& row : source.rows) {
    if (std::get<0>(row) == "/topic_1" || std::get<0>(row) == "/topic_3") expected.push_back(row);
  }
  Reader reader;
  EXPECT_EQ(ReadRows(out, &reader), expected);
  EXPECT_EQ(reader.channels().size(), 2u);
  EXPECT_EQ(reader.schemas().size(), 2u);
  EXPECT_EQ(report->channels, 2u);
}

TEST(McapRewrite, MergingTheTwoHalvesOfAFileGivesTheFileWithOneChannelPerTopic) {
  const Source source = MakeSource("merge_in.mcap", 3000);
  const Timestamp middle = std::get<2>(source.rows[1500]);
  RewriteOptions first_half;
  first_half.end_time = middle - 1;
  RewriteOptions second_half;
  second_half.start_time = middle;
  const std::string a = Path("merge_a.mcap");
  const std::string b = Path("merge_b.mcap");
  ASSERT_TRUE(Rewrite({source.path}, a, first_half).ok());
  ASSERT_TRUE(Rewrite({source.path}, b, second_half).ok());

  RewriteOptions merge;
  merge.merge_window_ns = 5'000'000;  // many windows, some empty, some split across both files
  const std::string out = Path("merge_out.mcap");
  // Given in the wrong order: the merge is by log time, not by argument order.
  const auto report = Rewrite({b, a}, out, merge);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  Reader reader;
  EXPECT_EQ(ReadRows(out, &reader), source.rows);
  EXPECT_EQ(reader.channels().size(), 4u);
  EXPECT_EQ(reader.schemas().size(), 4u);
  EXPECT_EQ(report->inputs, 2u);
}

TEST(McapRewrite, AFailureLeavesNothingAtTheOutput) {
  const Source source = MakeSource("fail_in.mcap", 100);
  const std::string out = Path("fail_out.mcap");
  struct Case {
    std::vector<std::string> inputs;
    std::string output;
    RewriteOptions options;
    StatusCode code;
  };
  RewriteOptions reversed;
  reversed.start_time = 10;
  reversed.end_time = 5;
  const std::vector<Case> cases = {
      {{}, out, {}, StatusCode::kInvalidArgument},
      {{source.path}, source.path, {}, StatusCode::kInvalidArgument},
      {{source.path, Path("missing.mcap")}, out, {}, StatusCode::kIoError},
      {{source.path}, out, reversed, StatusCode::kInvalidArgument},
      {{source.path}, Path("no-such-dir/out.mcap"), {}, StatusCode::kIoError},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.output);
    const auto report = Rewrite(c.inputs, c.output, c.options);
    ASSERT_FALSE(report.ok());
    EXPECT_EQ(report.status().code(), c.code) << report.status().ToString();
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(out + ".partial"));
  }
  // The input is untouched by an attempt to write over it.
  Reader reader;
  EXPECT_EQ(ReadRows(source.path, &reader), source.rows);
}

TEST(McapAtomicFile, AppearsOnlyOnCloseAndNotAtAllWhenAbandoned) {
  const std::string path = Path("atomic.mcap");
  const std::byte bytes[3] = {std::byte{1}, std::byte{2}, std::byte{3}};
  {
    auto file = AtomicFileWritable::Create(path);
    ASSERT_TRUE(file.ok());
    ASSERT_TRUE((*file)->Write(bytes, 3).ok());
    EXPECT_FALSE(fs::exists(path));
    EXPECT_TRUE(fs::exists(path + ".partial"));
  }  // abandoned
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".partial"));
  auto file = AtomicFileWritable::Create(path);
  ASSERT_TRUE(file.ok());
  ASSERT_TRUE((*file)->Write(bytes, 3).ok());
  ASSERT_TRUE((*file)->Close().ok());
  EXPECT_EQ(fs::file_size(path), 3u);
  EXPECT_FALSE(fs::exists(path + ".partial"));
}

}  // namespace
}  // namespace rover::mcap
