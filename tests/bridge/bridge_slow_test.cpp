// Recording from DDS at 10 kHz: 100 000 state-sized messages (VehicleState, ~0.9 kB
// of CDR) over 10 s from a reliable KEEP_ALL writer, recorded with zero loss.
// Labelled "slow"; the achieved numbers are in docs/BENCHMARKS.md.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "bridge_test_support.hpp"
#include "rover/mcap/reader.hpp"

namespace rover::bridge_test {
namespace {

TEST(BridgeRecordLoad, TenKilohertzForTenSecondsWithZeroLoss) {
  PublisherRun run;
  run.count = 100000;
  run.rate_hz = 10000.0;
  run.reliable = true;
  run.keep_all = true;
  RecordingResult rec;
  ASSERT_TRUE(RecordPublisherRun(run, &rec));
  const auto summary = rec.recorder_log.find("recording summary");
  ASSERT_NE(summary, std::string::npos) << rec.recorder_log;
  // Printed for docs/BENCHMARKS.md (throughput, CPU, queue high water).
  std::printf("%s\n%s\n", rec.recorder_log.substr(summary).c_str(), rec.publisher_log.c_str());
  EXPECT_NE(rec.recorder_log.find("lost 0;"), std::string::npos) << rec.recorder_log;

  rover::mcap::Reader reader;
  ASSERT_TRUE(reader.Open(rec.path).ok());
  EXPECT_TRUE(reader.complete());
  EXPECT_EQ(reader.statistics().message_count, 100000u);
  const auto states = ReadStates(rec.path);
  ASSERT_EQ(states.size(), 100000u);
  // Every seq exactly once. (Not in log_time order: log_time is the reception time, and
  // a sample repaired by the reliable protocol is received after later ones.)
  std::vector<std::uint8_t> seen(100001, 0);
  std::size_t bad = 0;
  for (const auto& m : states) {
    const std::uint64_t seq = m.state.seq();
    if (seq == 0 || seq > 100000 || seen[seq]++ != 0) ++bad;
  }
  EXPECT_EQ(bad, 0u);
}

}  // namespace
}  // namespace rover::bridge_test
