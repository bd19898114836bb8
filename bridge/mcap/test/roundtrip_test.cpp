// Files written by our writer read back identically through our reader, for every
// compression, via the summary and via the linear scan; the file layout follows the spec.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>

#include "rover/mcap/crc32.hpp"
#include "rover/mcap/info.hpp"
#include "test_files.hpp"

namespace rover::mcap {
namespace {

using test::Buf;
using test::ExpectedMessage;
using test::MakeTestFile;
using test::ReadAll;
using test::TestFileSpec;

TEST(Crc32, MatchesTheIeeeCheckValue) {
  // The standard check value of CRC-32/ISO-HDLC for "123456789".
  EXPECT_EQ(Crc32("123456789", 9), 0xCBF43926u);
  Crc32Accumulator acc;
  acc.Update("1234", 4);
  acc.Update("56789", 5);
  EXPECT_EQ(acc.Value(), 0xCBF43926u);
}

class McapRoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(McapRoundTrip, EveryMessageComesBackThroughSummaryAndScan) {
  TestFileSpec spec;
  spec.compression = GetParam();
  spec.channels = 12;
  spec.messages = 5000;
  const test::TestFile file = MakeTestFile(spec);
  for (const bool force_scan : {false, true}) {
    Reader reader;
    ReaderOptions options;
    options.force_scan = force_scan;
    ASSERT_TRUE(reader.Open(Buf(file.bytes), options).ok());
    EXPECT_TRUE(reader.complete());
    EXPECT_EQ(reader.used_summary(), !force_scan);
    EXPECT_TRUE(reader.warnings().empty()) << reader.warnings().front();
    EXPECT_EQ(reader.channels().size(), 12u);
    EXPECT_EQ(reader.schemas().size(), 12u);
    EXPECT_EQ(reader.statistics().message_count, 5000u);
    EXPECT_GT(reader.chunk_indexes().size(), 10u);  // 16 KiB chunks of ~120-byte records
    for (const ChunkIndex& ci : reader.chunk_indexes())
      EXPECT_EQ(ci.compression, CompressionName(GetParam()));
    Status status;
    const auto got = ReadAll(reader, &status);
    ASSERT_TRUE(status.ok()) << status.ToString();
    ASSERT_EQ(got.size(), file.messages.size());
    EXPECT_TRUE(got == file.messages);
    EXPECT_TRUE(reader.Verify().ok()) << reader.Verify().ToString();
  }
}

TEST_P(McapRoundTrip, TopicAndTimeFiltersSelectExactlyTheMatchingMessages) {
  TestFileSpec spec;
  spec.compression = GetParam();
  const test::TestFile file = MakeTestFile(spec);
  Reader reader;
  ASSERT_TRUE(reader.Open(Buf(file.bytes)).ok());
  ReadMessagesOptions options;
  options.topics = {"/topic_2", "/topic_5"};
  options.start_time = file.messages[1000].log_time;
  options.end_time = file.messages[2000].log_time;
  std::vector<ExpectedMessage> expected;
  for (const auto& m : file.messages) {
    const std::string topic = reader.channels().at(m.channel_id).topic;
    if ((topic == "/topic_2" || topic == "/topic_5") && m.log_time >= options.start_time &&
        m.log_time <= options.end_time) {
      expected.push_back(m);
    }
  }
  Status status;
  const auto got = ReadAll(reader, &status, options);
  ASSERT_TRUE(status.ok());
  EXPECT_GT(expected.size(), 100u);
  EXPECT_TRUE(got == expected);
}

INSTANTIATE_TEST_SUITE_P(AllCompressions, McapRoundTrip,
                         ::testing::Values(Compression::kNone, Compression::kZstd, Compression::kLz4),
                         [](const auto& param_info) {
                           return std::string(param_info.param == Compression::kNone
                                                  ? "none"
                                                  : CompressionName(param_info.param));
                         });

TEST(McapWriter, UnchunkedFilesAreReadByScanning) {
  TestFileSpec spec;
  spec.chunked = false;
  const test::TestFile file = MakeTestFile(spec);
  Reader reader;
  ASSERT_TRUE(reader.Open(Buf(file.bytes)).ok());
  EXPECT_TRUE(reader.used_summary());  // schemas, channels and statistics
  EXPECT_TRUE(reader.scanned());       // no chunk indexes: the messages are found by a scan
  EXPECT_TRUE(reader.warnings().empty());
  Status status;
  EXPECT_TRUE(ReadAll(reader, &status) == file.messages);
  EXPECT_TRUE(status.ok());
}

TEST(McapWriter, OutOfOrderLogTimesAreDeliveredInLogTimeOrder) {
  auto out = std::make_unique<BufferWritable>();
  BufferWritable* raw = out.get();
  Writer w;
  WriterOptions o;
  o.chunk_size_bytes = 64;  // many small chunks whose time ranges overlap
  ASSERT_TRUE(w.Open(std::move(out), o).ok());
  const std::uint16_t ch = w.AddChannel({0, 0, "/t", "cdr", {}}).value();
  const Timestamp times[] = {50, 10, 40, 20, 30, 10, 60, 5};
  std::uint32_t seq = 0;
  for (const Timestamp t : times) ASSERT_TRUE(w.Write({ch, seq++, t, t, nullptr, 0}).ok());
  ASSERT_TRUE(w.Close().ok());
  Reader r;
  ASSERT_TRUE(r.Open(Buf(raw->bytes())).ok());
  Status status;
  const auto got = ReadAll(r, &status);
  ASSERT_EQ(got.size(), 8u);
  std::vector<Timestamp> order;
  std::vector<std::uint32_t> seqs;
  for (const auto& m : got) order.push_back(m.log_time), seqs.push_back(m.sequence);
  EXPECT_EQ(order, (std::vector<Timestamp>{5, 10, 10, 20, 30, 40, 50, 60}));
  EXPECT_EQ(seqs[1], 1u);  // equal times keep file order
  EXPECT_EQ(seqs[2], 5u);
}

TEST(McapWriter, LayoutFollowsTheSpec) {
  const test::TestFile file = MakeTestFile(TestFileSpec{});
  const auto* p = reinterpret_cast<const std::uint8_t*>(file.bytes.data());
  const std::size_t n = file.bytes.size();
  ASSERT_GT(n, 50u);
  EXPECT_EQ(std::memcmp(p, kMagic.data(), 8), 0);
  EXPECT_EQ(std::memcmp(p + n - 8, kMagic.data(), 8), 0);
  EXPECT_EQ(p[8], 0x01);       // Header first
  EXPECT_EQ(p[n - 37], 0x02);  // Footer: opcode, length 20, then magic
  EXPECT_EQ(p[n - 36], 20);
  auto u64 = [&](std::size_t at) {
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | p[at + static_cast<std::size_t>(i)];
    return v;
  };
  const std::uint64_t summary_start = u64(n - 28);
  const std::uint64_t summary_offset_start = u64(n - 20);
  std::uint32_t summary_crc = 0;
  for (int i = 3; i >= 0; --i) summary_crc = (summary_crc << 8) | p[n - 12 + static_cast<std::size_t>(i)];
  ASSERT_GT(summary_start, 0u);
  ASSERT_GT(summary_offset_start, summary_start);
  // Summary CRC: summary start through the footer's summary_offset_start field.
  EXPECT_EQ(Crc32(p + summary_start, (n - 37 + 25) - summary_start), summary_crc);
  // Data End (13 bytes) right before the summary; its CRC covers the file up to it.
  const std::size_t data_end = summary_start - 13;
  EXPECT_EQ(p[data_end], 0x0F);
  std::uint32_t data_crc = 0;
  for (int i = 3; i >= 0; --i) data_crc = (data_crc << 8) | p[data_end + 9 + static_cast<std::size_t>(i)];
  EXPECT_EQ(Crc32(p, data_end), data_crc);
  // The summary offset section names each group: opcode + start + length.
  std::size_t pos = summary_offset_start;
  int groups = 0;
  while (pos < n - 37) {
    ASSERT_EQ(p[pos], 0x0E);
    const std::uint8_t group = p[pos + 9];
    const std::uint64_t start = u64(pos + 10);
    EXPECT_EQ(p[start], group);
    pos += 9 + 17;
    ++groups;
  }
  EXPECT_EQ(groups, 4);  // schemas, channels, chunk indexes, statistics
}

TEST(McapInfo, DescribesTopicsCountsRatesAndCompression) {
  TestFileSpec spec;
  spec.channels = 3;
  spec.messages = 3000;
  const test::TestFile file = MakeTestFile(spec);
  Reader reader;
  ASSERT_TRUE(reader.Open(Buf(file.bytes)).ok());
  const FileInfo info = Describe(reader);
  EXPECT_EQ(info.message_count, 3000u);
  ASSERT_EQ(info.channels.size(), 3u);
  std::uint64_t total = 0;
  for (const ChannelInfo& c : info.channels) {
    total += c.message_count;
    EXPECT_EQ(c.schema_encoding, "omgidl");
    EXPECT_EQ(c.metadata.at("qos"), "reliable");
  }
  EXPECT_EQ(total, 3000u);
  const double duration_s =
      static_cast<double>(file.messages.back().log_time - file.messages.front().log_time) * 1e-9;
  EXPECT_DOUBLE_EQ(info.duration_s, duration_s);
  EXPECT_NEAR(info.channels[0].rate_hz, static_cast<double>(info.channels[0].message_count) / duration_s,
              1e-9);
  ASSERT_EQ(info.compression.count("zstd"), 1u);
  EXPECT_LT(info.compression.at("zstd").compressed_bytes, info.compression.at("zstd").uncompressed_bytes);
  const std::string text = FormatInfo(info);
  EXPECT_NE(text.find("/topic_1"), std::string::npos);
  EXPECT_NE(text.find("pkg::msg::Type_1"), std::string::npos);
  EXPECT_NE(text.find("zstd"), std::string::npos);
}

TEST(McapWriter, MetadataAndAttachmentsRoundTrip) {
  auto out = std::make_unique<BufferWritable>();
  BufferWritable* raw = out.get();
  Writer w;
  ASSERT_TRUE(w.Open(std::move(out)).ok());
  ASSERT_TRUE(w.WriteMetadata({"run", {{"vehicle_id", "rover-1"}}}).ok());
  Attachment a{5, 6, "calib.txt", "text/plain", {std::byte{1}, std::byte{2}, std::byte{3}}};
  ASSERT_TRUE(w.WriteAttachment(a).ok());
  ASSERT_TRUE(w.Close().ok());
  for (const bool scan : {false, true}) {
    Reader r;
    ReaderOptions o;
    o.force_scan = scan;
    ASSERT_TRUE(r.Open(Buf(raw->bytes()), o).ok());
    ASSERT_EQ(r.metadata().size(), 1u);
    EXPECT_EQ(r.metadata()[0].metadata.at("vehicle_id"), "rover-1");
    ASSERT_EQ(r.attachment_indexes().size(), 1u);
    auto got = r.ReadAttachment(r.attachment_indexes()[0]);
    ASSERT_TRUE(got.ok()) << got.status().ToString();
    EXPECT_EQ(got.value().data, a.data);
    EXPECT_EQ(got.value().name, "calib.txt");
  }
}

TEST(McapWriter, ApiMisuseIsAStatusNotACrash) {
  Writer w;
  EXPECT_EQ(w.Write({1, 0, 0, 0, nullptr, 0}).code(), StatusCode::kInvalidArgument);
  ASSERT_TRUE(w.Open(std::make_unique<BufferWritable>()).ok());
  EXPECT_EQ(w.Write({9, 0, 0, 0, nullptr, 0}).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(w.AddChannel({0, 77, "/x", "cdr", {}}).status().code(), StatusCode::kInvalidArgument);
  const auto id = w.AddSchema({0, "a::B", "omgidl", "struct B {};"});
  ASSERT_TRUE(id.ok());
  EXPECT_EQ(w.AddSchema({0, "a::B", "omgidl", "struct B {};"}).value(), id.value());  // deduplicated
  EXPECT_FALSE(w.AddSchema({id.value(), "other", "omgidl", ""}).ok());
  EXPECT_TRUE(w.Close().ok());
  EXPECT_FALSE(w.Close().ok());
}

TEST(McapWriter, SplitByClosingAndReopening) {
  Writer w;
  std::vector<std::vector<std::byte>> files;
  for (int part = 0; part < 3; ++part) {
    ASSERT_TRUE(w.Open(std::make_unique<BufferWritable>()).ok());
    const std::uint16_t ch = w.AddChannel({0, 0, "/t", "cdr", {}}).value();
    for (std::uint32_t i = 0; i < 10; ++i)
      ASSERT_TRUE(w.Write({ch, i, i + 100u * static_cast<unsigned>(part), 0, nullptr, 0}).ok());
    ASSERT_TRUE(w.Close().ok());
    auto out = w.ReleaseOutput();
    files.push_back(static_cast<BufferWritable*>(out.get())->bytes());
  }
  for (const auto& f : files) {
    Reader r;
    ASSERT_TRUE(r.Open(Buf(f)).ok());
    EXPECT_EQ(r.statistics().message_count, 10u);
  }
}

}  // namespace
}  // namespace rover::mcap
