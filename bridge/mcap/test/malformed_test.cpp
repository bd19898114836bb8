// Truncated, bit-flipped and oversized-length inputs give statuses and warnings, never
// crashes, huge allocations or wrong messages.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "rover/mcap/info.hpp"
#include "test_files.hpp"

namespace rover::mcap {
namespace {

using test::Buf;
using test::ExpectedMessage;

// Messages read from a damaged file must be genuine: each equals the original with
// the same sequence number (sequences are unique in the test files).
void ExpectGenuine(const std::vector<ExpectedMessage>& got, const std::vector<ExpectedMessage>& original) {
  for (const ExpectedMessage& m : got) {
    ASSERT_LT(m.sequence, original.size());
    ASSERT_TRUE(m == original[m.sequence]) << "message " << m.sequence << " altered";
  }
}

TEST(McapMalformed, EveryTruncationOpensOrFailsCleanlyAndYieldsAPrefix) {
  test::TestFileSpec spec;
  spec.messages = 400;
  spec.chunk_size_bytes = 2048;
  const test::TestFile file = test::MakeTestFile(spec);
  std::size_t cuts = 0;
  for (std::size_t n = 0; n < file.bytes.size(); n += 7) {
    ++cuts;
    std::vector<std::byte> cut(file.bytes.begin(), file.bytes.begin() + static_cast<std::ptrdiff_t>(n));
    Reader reader;
    const Status open = reader.Open(Buf(cut));
    if (n < 8) {
      EXPECT_EQ(open.code(), StatusCode::kBadMagic);
      continue;
    }
    ASSERT_TRUE(open.ok()) << "cut at " << n << ": " << open.ToString();
    EXPECT_FALSE(reader.complete());
    EXPECT_FALSE(reader.warnings().empty());
    Status status;
    const auto got = test::ReadAll(reader, &status);
    EXPECT_TRUE(status.ok()) << status.ToString();  // the scan only indexes intact records
    ExpectGenuine(got, file.messages);
    // Whole chunks survive: what is read is exactly the first got.size() messages.
    ASSERT_LE(got.size(), file.messages.size());
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i].sequence, i);
    EXPECT_LE(reader.valid_data_end(), n);
    (void)FormatInfo(Describe(reader));
  }
  EXPECT_GT(cuts, 100u);
}

TEST(McapMalformed, RandomBitFlipsGiveErrorsNotCrashes) {
  const test::TestFile file = test::MakeTestFile(test::TestFileSpec{});
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::size_t> where(0, file.bytes.size() - 1);
  std::uniform_int_distribution<int> bit(0, 7);
  int crc_errors = 0;
  int open_failures = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<std::byte> b = file.bytes;
    const int flips = 1 + trial % 3;
    for (int f = 0; f < flips; ++f) b[where(rng)] ^= static_cast<std::byte>(1 << bit(rng));
    Reader reader;
    ReaderOptions options;
    options.max_record_bytes = 64 << 20;
    if (!reader.Open(Buf(b), options).ok()) {
      ++open_failures;
      continue;
    }
    Status status;
    ReadMessagesOptions ro;
    const auto got = test::ReadAll(reader, &status, ro);
    const Status verify = reader.Verify();
    if (status.code() == StatusCode::kCrcMismatch || verify.code() == StatusCode::kCrcMismatch) ++crc_errors;
    // A flip inside chunk records is caught by the chunk CRC, so whatever is delivered
    // is genuine except for flips in unchecked places (message-index offsets are unused).
    if (status.ok()) ExpectGenuine(got, file.messages);
  }
  // Most of the file is compressed chunk data covered by CRCs (or zstd's own checks).
  EXPECT_GT(crc_errors + open_failures, 100);
  EXPECT_GT(crc_errors, 50);
}

TEST(McapMalformed, FlippedChunkRecordsAreReportedAsCrcMismatch) {
  test::TestFileSpec spec;
  spec.compression = Compression::kNone;  // records stored as-is: the flip reaches the CRC check
  const test::TestFile file = test::MakeTestFile(spec);
  Reader clean;
  ASSERT_TRUE(clean.Open(Buf(file.bytes)).ok());
  const ChunkIndex ci = clean.chunk_indexes().at(2);
  std::vector<std::byte> b = file.bytes;
  b[ci.chunk_start_offset + ci.chunk_length - 10] ^= std::byte{0x10};  // inside the last record's payload
  Reader reader;
  ASSERT_TRUE(reader.Open(Buf(b)).ok());
  Status status;
  (void)test::ReadAll(reader, &status);
  EXPECT_EQ(status.code(), StatusCode::kCrcMismatch) << status.ToString();
  EXPECT_NE(status.message().find(std::to_string(ci.chunk_start_offset)), std::string::npos);
  ReadMessagesOptions skip;
  skip.skip_corrupt_chunks = true;
  ReadMessagesStats stats;
  const auto got = [&] {
    std::vector<ExpectedMessage> v;
    EXPECT_TRUE(reader
                    .ReadMessages(
                        skip,
                        [&](const MessageView& m) {
                          v.push_back(
                              {m.message.channel_id, m.message.sequence, m.message.log_time,
                               m.message.publish_time,
                               std::vector<std::byte>(m.message.data, m.message.data + m.message.data_size)});
                          return true;
                        },
                        &stats)
                    .ok());
    return v;
  }();
  EXPECT_EQ(stats.chunks_skipped, 1u);
  EXPECT_LT(got.size(), file.messages.size());
  ExpectGenuine(got, file.messages);
}

void PutU64(std::vector<std::byte>& b, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<std::byte>(v >> (8 * i));
}

TEST(McapMalformed, OversizedRecordLengthsAreBoundedByTheFileSize) {
  const test::TestFile file = test::MakeTestFile(test::TestFileSpec{});
  Reader clean;
  ASSERT_TRUE(clean.Open(Buf(file.bytes)).ok());
  const std::uint64_t chunk = clean.chunk_indexes().at(1).chunk_start_offset;
  for (const std::uint64_t huge : {~std::uint64_t{0}, std::uint64_t{1} << 62, std::uint64_t{1} << 40,
                                   static_cast<std::uint64_t>(file.bytes.size()) + 1}) {
    // (a) The header record's length.
    std::vector<std::byte> b = file.bytes;
    PutU64(b, 9, huge);
    Reader r1;
    ASSERT_TRUE(r1.Open(Buf(b)).ok());
    EXPECT_FALSE(r1.warnings().empty());
    // (b) A chunk record's length: the summary still works; reading that chunk fails.
    b = file.bytes;
    PutU64(b, chunk + 1, huge);
    Reader r2;
    ASSERT_TRUE(r2.Open(Buf(b)).ok());
    Status status;
    (void)test::ReadAll(r2, &status);
    EXPECT_EQ(status.code(), StatusCode::kTruncated) << status.ToString();
    // (c) The same through the scan: the scan stops there and keeps the chunks before it.
    Reader r3;
    ReaderOptions scan;
    scan.force_scan = true;
    ASSERT_TRUE(r3.Open(Buf(b), scan).ok());
    EXPECT_EQ(r3.chunk_indexes().size(), 1u);
    EXPECT_EQ(r3.valid_data_end(), chunk);
    // (d) The chunk's uncompressed size (a decompression bomb claim).
    b = file.bytes;
    PutU64(b, chunk + 9 + 16, huge);
    Reader r4;
    ASSERT_TRUE(r4.Open(Buf(b)).ok());
    (void)test::ReadAll(r4, &status);
    EXPECT_FALSE(status.ok());
  }
}

TEST(McapMalformed, UnknownOpcodesAreSkipped) {
  const test::TestFile file = test::MakeTestFile(test::TestFileSpec{});
  // Insert an application record (opcode 0x80, 5 bytes) right after the header.
  Reader clean;
  ASSERT_TRUE(clean.Open(Buf(file.bytes)).ok());
  const std::size_t header_end = clean.chunk_indexes().front().chunk_start_offset;
  std::vector<std::byte> extra = {std::byte{0x80}, std::byte{5}, std::byte{0}, std::byte{0}, std::byte{0},
                                  std::byte{0},    std::byte{0}, std::byte{0}, std::byte{0}, std::byte{1},
                                  std::byte{2},    std::byte{3}, std::byte{4}, std::byte{5}};
  std::vector<std::byte> b(file.bytes.begin(), file.bytes.begin() + static_cast<std::ptrdiff_t>(header_end));
  b.insert(b.end(), extra.begin(), extra.end());
  b.insert(b.end(), file.bytes.begin() + static_cast<std::ptrdiff_t>(header_end), file.bytes.end());
  Reader reader;
  ReaderOptions scan;
  scan.force_scan = true;  // the summary's offsets are now off by 14: scan
  ASSERT_TRUE(reader.Open(Buf(b), scan).ok());
  Status status;
  EXPECT_TRUE(test::ReadAll(reader, &status) == file.messages);
  EXPECT_TRUE(status.ok());
}

TEST(McapMalformed, NotMcapIsRejected) {
  Reader r;
  EXPECT_EQ(r.Open(Buf({})).code(), StatusCode::kBadMagic);
  std::vector<std::byte> junk(100, std::byte{0x42});
  EXPECT_EQ(r.Open(Buf(junk)).code(), StatusCode::kBadMagic);
  EXPECT_EQ(r.Open("/nonexistent/file.mcap").code(), StatusCode::kIoError);
  EXPECT_EQ(r.ReadMessages({}, [](const MessageView&) { return true; }).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace rover::mcap
