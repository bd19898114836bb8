// A recorder killed after Flush() leaves a file that Recover() turns into a complete one
// holding every message up to the last flush.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "rover/mcap/recover.hpp"
#include "test_files.hpp"

namespace rover::mcap {
namespace {

using test::Buf;

struct Recovered {
  RecoverReport report;
  std::vector<std::byte> bytes;
};

Recovered RecoverBuffer(const std::vector<std::byte>& in) {
  BufferWritable out;
  auto r = Recover(Buf(in), out);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return {r.ok() ? r.value() : RecoverReport{}, out.bytes()};
}

TEST(McapRecover, KilledMidChunkKeepsEverythingUpToTheLastFlush) {
  test::TestFileSpec spec;
  spec.messages = 4000;
  spec.flush_every = 500;           // the recorder's 1 s flush tick
  spec.chunk_size_bytes = 1 << 20;  // chunks close only on flush
  const test::TestFile full = test::MakeTestFile(spec, /*close=*/false);
  ASSERT_EQ(full.flush_points.size(), 8u);
  // Kill points: right after flush 5, and anywhere inside the chunk record written
  // after it (a torn chunk): everything up to flush 5 survives, the torn chunk is lost.
  const auto [flushed_size, flushed_messages] = full.flush_points[4];
  Reader scan;
  ASSERT_TRUE(scan.Open(Buf(full.bytes)).ok());
  ASSERT_EQ(scan.chunk_indexes().size(), 8u);
  const ChunkIndex& torn_chunk = scan.chunk_indexes()[5];
  ASSERT_EQ(torn_chunk.chunk_start_offset, flushed_size);
  const std::size_t chunk_end = torn_chunk.chunk_start_offset + torn_chunk.chunk_length;
  for (const std::size_t cut : {flushed_size, flushed_size + 1, flushed_size + 9, flushed_size + 40,
                                (flushed_size + chunk_end) / 2, chunk_end - 1}) {
    std::vector<std::byte> torn(full.bytes.begin(), full.bytes.begin() + static_cast<std::ptrdiff_t>(cut));
    const Recovered rec = RecoverBuffer(torn);
    EXPECT_EQ(rec.report.messages_recovered, flushed_messages) << "cut " << cut;
    EXPECT_EQ(rec.report.chunks_recovered, 5u);
    EXPECT_EQ(rec.report.bytes_lost, cut - flushed_size);
    EXPECT_FALSE(rec.report.input_was_complete);
    Reader reader;
    ASSERT_TRUE(reader.Open(Buf(rec.bytes)).ok());
    EXPECT_TRUE(reader.complete());
    EXPECT_TRUE(reader.used_summary());
    EXPECT_TRUE(reader.Verify().ok()) << reader.Verify().ToString();
    EXPECT_EQ(reader.statistics().message_count, flushed_messages);
    EXPECT_EQ(reader.channels().size(), 7u);
    Status status;
    const auto got = test::ReadAll(reader, &status);
    ASSERT_TRUE(status.ok());
    const std::vector<test::ExpectedMessage> expected(
        full.messages.begin(), full.messages.begin() + static_cast<std::ptrdiff_t>(flushed_messages));
    EXPECT_TRUE(got == expected);
  }
}

// A chunk record that made it to disk whole is kept even if its message indexes did not.
TEST(McapRecover, MessageIndexesAreRebuiltWhenTheKillHitThem) {
  test::TestFileSpec spec;
  spec.messages = 1000;
  spec.flush_every = 250;
  spec.chunk_size_bytes = 1 << 20;
  const test::TestFile full = test::MakeTestFile(spec, false);
  Reader r;
  ASSERT_TRUE(r.Open(Buf(full.bytes)).ok());
  ASSERT_EQ(r.chunk_indexes().size(), 4u);
  const ChunkIndex& last = r.chunk_indexes().back();
  // Cut after the last chunk record but inside its message indexes.
  const std::size_t cut = last.chunk_start_offset + last.chunk_length + 5;
  const Recovered rec = RecoverBuffer(
      std::vector<std::byte>(full.bytes.begin(), full.bytes.begin() + static_cast<std::ptrdiff_t>(cut)));
  EXPECT_EQ(rec.report.messages_recovered, 1000u);
  EXPECT_EQ(rec.report.bytes_lost, 5u);
}

TEST(McapRecover, CompleteFileRoundTripsAndCorruptChunksAreCounted) {
  test::TestFileSpec spec;
  spec.compression = Compression::kLz4;
  const test::TestFile file = test::MakeTestFile(spec);
  Recovered rec = RecoverBuffer(file.bytes);
  EXPECT_TRUE(rec.report.input_was_complete);
  EXPECT_EQ(rec.report.bytes_lost, 0u);
  EXPECT_EQ(rec.report.messages_recovered, file.messages.size());
  Reader r;
  ASSERT_TRUE(r.Open(Buf(rec.bytes)).ok());
  EXPECT_EQ(r.chunk_indexes().front().compression, "lz4");  // input compression kept

  Reader clean;
  ASSERT_TRUE(clean.Open(Buf(file.bytes)).ok());
  std::vector<std::byte> damaged = file.bytes;
  const ChunkIndex& ci = clean.chunk_indexes().at(3);
  damaged[ci.chunk_start_offset + ci.chunk_length / 2] ^= std::byte{0xFF};
  rec = RecoverBuffer(damaged);
  EXPECT_EQ(rec.report.chunks_corrupt, 1u);
  EXPECT_LT(rec.report.messages_recovered, file.messages.size());
  EXPECT_GT(rec.report.messages_recovered, file.messages.size() / 2);
  EXPECT_NE(FormatRecoverReport(rec.report).find("corrupt"), std::string::npos);
}

TEST(McapRecover, WorksOnFilesAndRefusesToOverwriteItsInput) {
  test::TestFileSpec spec;
  spec.flush_every = 300;
  const test::TestFile file = test::MakeTestFile(spec, false);
  const std::string in = ::testing::TempDir() + "mcap_recover_in.mcap";
  const std::string out = ::testing::TempDir() + "mcap_recover_out.mcap";
  {
    std::ofstream f(in, std::ios::binary);
    f.write(reinterpret_cast<const char*>(file.bytes.data()),
            static_cast<std::streamsize>(file.bytes.size()));
  }
  auto r = Recover(in, out);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r.value().messages_recovered, file.flush_points.back().second);
  Reader reader;
  ASSERT_TRUE(reader.Open(out).ok());
  EXPECT_TRUE(reader.used_summary());
  EXPECT_EQ(Recover(in, in).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Recover("/nonexistent.mcap", out).status().code(), StatusCode::kIoError);
  std::remove(in.c_str());
  std::remove(out.c_str());
}

}  // namespace
}  // namespace rover::mcap
