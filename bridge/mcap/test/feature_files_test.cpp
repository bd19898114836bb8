// The reader, Describe() and Recover() on files written by another implementation:
// tests/interop/mcap_features/generate.mjs builds, with @mcap/core's McapRecordBuilder
// and McapChunkBuilder, every data layout (messages outside chunks; chunks stored / zstd
// / lz4, with and without message indexes) crossed with every subset of the summary
// groups and no summary at all, with padded records, unknown opcodes and out-of-order
// log times, schema-less channels, repeated schemas and channels, attachments and
// metadata. Each must read with exactly the manifest's content; each (and each cut at
// seeded random offsets) must recover every intact record into a file that this reader
// and @mcap/core (check.mjs) accept.
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>

#include "rover/mcap/info.hpp"
#include "rover/mcap/reader.hpp"
#include "rover/mcap/recover.hpp"
#include "command.hpp"
#include "test_files.hpp"

namespace rover::mcap {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using rover::testing::CommandResult;
using rover::testing::RunCommand;
using test::Buf;

std::vector<std::byte> ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> out(raw.size());
  std::transform(raw.begin(), raw.end(), out.begin(), [](char c) { return static_cast<std::byte>(c); });
  return out;
}

void WriteBytes(const fs::path& path, const std::vector<std::byte>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

test::ExpectedMessage FromJson(const json& m) {
  test::ExpectedMessage e;
  e.channel_id = m.at("channelId").get<std::uint16_t>();
  e.sequence = m.at("sequence").get<std::uint32_t>();
  e.log_time = std::stoull(m.at("logTime").get<std::string>());
  e.publish_time = std::stoull(m.at("publishTime").get<std::string>());
  for (const auto& b : m.at("data")) e.data.push_back(static_cast<std::byte>(b.get<int>()));
  return e;
}

// What a reader must hold of a file cut at `cut` bytes (everything when cut = size).
struct Expected {
  std::vector<test::ExpectedMessage> messages;  // log-time order, ties in file order
  std::vector<json> schemas;
  std::vector<json> channels;
  std::vector<json> attachments;
  std::vector<json> metadata;
};

Expected ExpectedUpTo(const json& entry, std::uint64_t cut) {
  Expected e;
  for (const auto& m : entry.at("messages")) {
    if (m.at("end").get<std::uint64_t>() <= cut) e.messages.push_back(FromJson(m));
  }
  for (const char* group : {"schemas", "channels", "attachments", "metadata"}) {
    std::vector<json>& out = std::string(group) == "schemas"       ? e.schemas
                             : std::string(group) == "channels"    ? e.channels
                             : std::string(group) == "attachments" ? e.attachments
                                                                   : e.metadata;
    for (const auto& r : entry.at(group)) {
      if (r.at("end").get<std::uint64_t>() <= cut) out.push_back(r);
    }
  }
  return e;
}

// Every check on one opened reader against what it must hold; `where` names the case.
void ExpectContent(Reader& reader, const Expected& e, const std::string& where) {
  SCOPED_TRACE(where);
  Status status;
  const auto got = test::ReadAll(reader, &status);
  EXPECT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(got.size(), e.messages.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_TRUE(got[i] == e.messages[i])
        << "message " << i << ": sequence " << got[i].sequence << " log time " << got[i].log_time
        << ", expected sequence " << e.messages[i].sequence;
  }
  // File order: the same messages.
  ReadMessagesOptions file_order;
  file_order.order = ReadOrder::kFile;
  auto unordered = test::ReadAll(reader, &status, file_order);
  EXPECT_TRUE(status.ok()) << status.ToString();
  auto by_sequence = [](const test::ExpectedMessage& a, const test::ExpectedMessage& b) {
    return a.sequence < b.sequence;
  };
  auto expected_sorted = e.messages;
  std::sort(unordered.begin(), unordered.end(), by_sequence);
  std::sort(expected_sorted.begin(), expected_sorted.end(), by_sequence);
  EXPECT_TRUE(unordered == expected_sorted);

  // A topic filter (message indexes, where there are any, let chunks be skipped).
  ReadMessagesOptions alpha;
  alpha.topics = {"/alpha"};
  const auto only_alpha = test::ReadAll(reader, &status, alpha);
  EXPECT_TRUE(status.ok()) << status.ToString();
  std::vector<test::ExpectedMessage> expected_alpha;
  for (const auto& m : e.messages) {
    if (m.channel_id == 1) expected_alpha.push_back(m);
  }
  EXPECT_TRUE(only_alpha == expected_alpha);

  for (const json& s : e.schemas) {
    const auto it = reader.schemas().find(s.at("id").get<std::uint16_t>());
    ASSERT_NE(it, reader.schemas().end()) << "schema " << s.at("id");
    EXPECT_EQ(it->second.name, s.at("name").get<std::string>());
    EXPECT_EQ(it->second.encoding, s.at("encoding").get<std::string>());
    EXPECT_EQ(it->second.data, s.at("data").get<std::string>());
  }
  for (const json& c : e.channels) {
    const auto it = reader.channels().find(c.at("id").get<std::uint16_t>());
    ASSERT_NE(it, reader.channels().end()) << "channel " << c.at("id");
    EXPECT_EQ(it->second.topic, c.at("topic").get<std::string>());
    EXPECT_EQ(it->second.schema_id, c.at("schemaId").get<std::uint16_t>());
    EXPECT_EQ(it->second.message_encoding, c.at("messageEncoding").get<std::string>());
    EXPECT_EQ(it->second.metadata, (c.at("metadata").get<std::map<std::string, std::string>>()));
  }
  ASSERT_EQ(reader.attachment_indexes().size(), e.attachments.size());
  for (std::size_t i = 0; i < e.attachments.size(); ++i) {
    const json& a = e.attachments[i];
    auto got_a = reader.ReadAttachment(reader.attachment_indexes()[i]);
    ASSERT_TRUE(got_a.ok()) << got_a.status().ToString();
    EXPECT_EQ(got_a->name, a.at("name").get<std::string>());
    EXPECT_EQ(got_a->media_type, a.at("mediaType").get<std::string>());
    EXPECT_EQ(got_a->log_time, std::stoull(a.at("logTime").get<std::string>()));
    EXPECT_EQ(got_a->create_time, std::stoull(a.at("createTime").get<std::string>()));
    std::vector<std::byte> data;
    for (const auto& b : a.at("data")) data.push_back(static_cast<std::byte>(b.get<int>()));
    EXPECT_TRUE(got_a->data == data);
  }
  ASSERT_EQ(reader.metadata().size(), e.metadata.size());
  for (std::size_t i = 0; i < e.metadata.size(); ++i) {
    EXPECT_EQ(reader.metadata()[i].name, e.metadata[i].at("name").get<std::string>());
    EXPECT_EQ(reader.metadata()[i].metadata,
              (e.metadata[i].at("metadata").get<std::map<std::string, std::string>>()));
  }
}

class McapFeatureFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tool_dir_ = fs::path(ROVER_MCAP_FEATURES_DIR);
    if (!fs::exists(tool_dir_ / "node_modules" / "@mcap" / "core")) return;
    // Per process: ctest runs each test case of this binary as its own process, in parallel.
    dir_ = fs::path(::testing::TempDir()) / ("mcap_feature_files_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const CommandResult generated =
        RunCommand("node '" + (tool_dir_ / "generate.mjs").string() + "' '" + dir_.string() + "' 2>&1");
    if (generated.exit_code != 0) {
      error_ = "generate.mjs failed (" + std::to_string(generated.exit_code) + "): " + generated.output;
      return;
    }
    std::ifstream in(dir_ / "manifest.json");
    manifest_ = json::parse(in);
  }
  static void TearDownTestSuite() {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  void SetUp() override {
    if (!fs::exists(tool_dir_ / "node_modules" / "@mcap" / "core")) {
      GTEST_SKIP() << "node_modules missing in " << tool_dir_ << ": run scripts/setup-node.sh";
    }
    ASSERT_TRUE(error_.empty()) << error_;
    ASSERT_GT(manifest_.size(), 500u);
  }
  static inline fs::path tool_dir_;
  static inline fs::path dir_;
  static inline json manifest_;
  static inline std::string error_;
};

void ReadsExactlyWithAndWithoutTheSummary(const json& manifest, const fs::path& dir) {
  for (const json& entry : manifest) {
    const std::string name =
        entry.at("file").get<std::string>() + " [" + entry.at("features").get<std::string>() + "]";
    const auto bytes = ReadBytes(dir / entry.at("file").get<std::string>());
    const Expected all = ExpectedUpTo(entry, bytes.size());
    for (const bool scan : {false, true}) {
      Reader reader;
      ReaderOptions options;
      options.force_scan = scan;
      ASSERT_TRUE(reader.Open(Buf(bytes), options).ok()) << name;
      EXPECT_TRUE(reader.complete()) << name;
      EXPECT_TRUE(reader.warnings().empty()) << name << ": " << reader.warnings().front();
      ExpectContent(reader, all, name + (scan ? " (scan)" : " (summary)"));
      EXPECT_TRUE(reader.Verify().ok()) << name;
      if (::testing::Test::HasFailure()) return;  // one file's story, not five hundred
    }
  }
}

void InfoAcceptsEveryFileWithExactCounts(const json& manifest, const fs::path& dir) {
  for (const json& entry : manifest) {
    const std::string name =
        entry.at("file").get<std::string>() + " [" + entry.at("features").get<std::string>() + "]";
    Reader reader;
    ASSERT_TRUE(reader.Open((dir / entry.at("file").get<std::string>()).string()).ok()) << name;
    const FileInfo info = Describe(reader);
    EXPECT_TRUE(info.complete) << name;
    EXPECT_TRUE(info.warnings.empty()) << name << ": " << FormatInfo(info);
    EXPECT_EQ(info.message_count, entry.at("messages").size()) << name;
    EXPECT_EQ(info.channels.size(), entry.at("channels").size()) << name;
    EXPECT_EQ(info.schema_count, entry.at("schemas").size()) << name;
    EXPECT_EQ(info.attachment_count, entry.at("attachments").size()) << name;
    EXPECT_EQ(info.metadata_count, entry.at("metadata").size()) << name;
    std::map<std::uint16_t, std::uint64_t> counts;
    Timestamp first = ~Timestamp{0};
    Timestamp last = 0;
    for (const auto& m : entry.at("messages")) {
      ++counts[m.at("channelId").get<std::uint16_t>()];
      const Timestamp t = std::stoull(m.at("logTime").get<std::string>());
      first = std::min(first, t);
      last = std::max(last, t);
    }
    for (const ChannelInfo& c : info.channels)
      EXPECT_EQ(c.message_count, counts[c.id]) << name << " " << c.topic;
    EXPECT_EQ(info.start_time, first) << name;
    EXPECT_EQ(info.end_time, last) << name;
    if (::testing::Test::HasFailure()) return;
  }
}

void RecoverKeepsEveryIntactRecordOfWholeAndCutFiles(const json& manifest, const fs::path& dir,
                                                     const fs::path& tool_dir) {
  const fs::path out_dir = dir / "recovered";
  fs::create_directories(out_dir);
  std::mt19937 rng(16016);
  std::vector<std::string> outputs;
  for (const json& entry : manifest) {
    const std::string file = entry.at("file").get<std::string>();
    const std::string name = file + " [" + entry.at("features").get<std::string>() + "]";
    const auto bytes = ReadBytes(dir / file);
    std::vector<std::size_t> cuts = {bytes.size()};
    for (int k = 0; k < 2; ++k)
      cuts.push_back(std::uniform_int_distribution<std::size_t>(8, bytes.size() - 1)(rng));
    for (const std::size_t cut : cuts) {
      const std::string where =
          name + " cut at " + std::to_string(cut) + " of " + std::to_string(bytes.size());
      std::vector<std::byte> input(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut));
      BufferWritable output;
      auto report = Recover(Buf(input), output);
      ASSERT_TRUE(report.ok()) << where << ": " << report.status().ToString();
      EXPECT_EQ(report->messages_recovered, ExpectedUpTo(entry, cut).messages.size()) << where;
      Reader reader;
      ASSERT_TRUE(reader.Open(Buf(output.bytes())).ok()) << where;
      EXPECT_TRUE(reader.complete() && reader.used_summary() && !reader.scanned()) << where;
      EXPECT_TRUE(reader.warnings().empty()) << where;
      ExpectContent(reader, ExpectedUpTo(entry, cut), where);
      const fs::path out = out_dir / (fs::path(file).stem().string() + "_" + std::to_string(cut) + ".mcap");
      WriteBytes(out, output.bytes());
      outputs.push_back(out.string());
      if (::testing::Test::HasFailure()) return;
    }
  }
  // Foxglove's reader opens every recovered file through its summary.
  std::string command = "node '" + (tool_dir / "check.mjs").string() + "' --indexed";
  for (const std::string& o : outputs) command += " '" + o + "'";
  const CommandResult checked = RunCommand(command + " 2>&1");
  std::istringstream lines(checked.output);
  std::size_t ok = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) continue;
    const json r = json::parse(line, nullptr, false);
    ASSERT_FALSE(r.is_discarded()) << line;
    EXPECT_TRUE(r.at("ok").get<bool>()) << r.dump();
    if (r.at("ok").get<bool>()) ++ok;
  }
  EXPECT_EQ(checked.exit_code, 0) << checked.output;
  EXPECT_EQ(ok, outputs.size());
}

// One test (one generation of the 511 files): ctest runs each test case as a process.
TEST_F(McapFeatureFiles, EveryFeatureCombinationReadsDescribesAndRecovers) {
  {
    SCOPED_TRACE("read through the summary and by scan");
    ReadsExactlyWithAndWithoutTheSummary(manifest_, dir_);
  }
  {
    SCOPED_TRACE("info");
    InfoAcceptsEveryFileWithExactCounts(manifest_, dir_);
  }
  {
    SCOPED_TRACE("recover whole and cut files");
    RecoverKeepsEveryIntactRecordOfWholeAndCutFiles(manifest_, dir_, tool_dir_);
  }
}

}  // namespace
}  // namespace rover::mcap
