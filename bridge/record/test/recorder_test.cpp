// The recorder on an in-process pair of participants (a fresh domain each run): a
// failure of the MCAP writer reaches Stop() and Stats() with its own code and message.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "process.hpp"
#include "rover/dds/participant.hpp"
#include "rover/dds/qos.hpp"
#include "rover/dds/raw_writer.hpp"
#include "rover/record/recorder.hpp"

namespace {

namespace fs = std::filesystem;
using rover::StatusCode;

rover::dds::ParticipantOptions Options(int domain, const std::string& name) {
  rover::dds::ParticipantOptions options;
  options.domain_id = domain;
  options.name = name;
  return options;
}

TEST(Recorder, StopReportsTheWritersOwnCode) {
  const int domain = rover::testing::FreshDomainId();
  const fs::path dir = fs::temp_directory_path() / ("recorder_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);

  auto recorder_participant = rover::record::CreateDisabledParticipant(Options(domain, "recorder_test"));
  ASSERT_TRUE(recorder_participant.ok()) << recorder_participant.status().ToString();
  rover::record::RecorderOptions options;
  options.output_path = (dir / "x.mcap").string();
  // A compression the writer does not know: its first chunk fails with kUnsupported, a
  // writer-side failure other than kIoError that a test can cause without a broken disk.
  options.compression = static_cast<rover::mcap::Compression>(99);
  options.flush_interval_s = 0.05;
  auto recorder = rover::record::Recorder::Create(**recorder_participant, options);
  ASSERT_TRUE(recorder.ok()) << recorder.status().ToString();

  auto publisher = rover::dds::Participant::Create(Options(domain, "recorder_test_publisher"));
  ASSERT_TRUE(publisher.ok()) << publisher.status().ToString();
  rover::topics::QosSpec spec;
  spec.reliability = rover::topics::Reliability::kReliable;
  auto writer = rover::dds::RawWriter::Create(**publisher, "rt/test/blob", "test::Blob", false,
                                              rover::dds::WriterQos(spec));
  ASSERT_TRUE(writer.ok()) << writer.status().ToString();
  rover::dds::RawSample sample;
  sample.bytes.assign(4 + 8, std::byte{0});
  sample.bytes[1] = std::byte{1};  // little-endian CDR encapsulation header
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!(*recorder)->Failed() && std::chrono::steady_clock::now() < deadline) {
    (void)(*writer)->Write(sample);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE((*recorder)->Failed()) << "no sample reached the file side";

  const rover::Status status = (*recorder)->Stop();
  EXPECT_EQ(status.code(), StatusCode::kUnsupported) << status.ToString();
  EXPECT_NE(status.message().find("unknown compression"), std::string::npos) << status.ToString();
  EXPECT_EQ((*recorder)->Stats().error, status.ToString());
  // Idempotent: the same Status again.
  EXPECT_EQ((*recorder)->Stop().code(), StatusCode::kUnsupported);
  recorder->reset();
  std::error_code ec;
  fs::remove_all(dir, ec);
}

}  // namespace
