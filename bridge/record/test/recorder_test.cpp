// The recorder on an in-process pair of participants (a fresh domain each run): a
// failure of the MCAP writer reaches Stop() and Stats() with its own code and message;
// the file's loss record counts the seq values a publisher skipped and the samples a
// recorder that falls behind drops.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include "process.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/dds/participant.hpp"
#include "rover/dds/qos.hpp"
#include "rover/dds/raw_writer.hpp"
#include "rover/idl/topics.hpp"
#include "rover/mcap/reader.hpp"
#include "rover/record/recorder.hpp"
#include "rover_msgsPubSubTypes.h"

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

// A recorder of rt/rover/state on a fresh domain and a reliable KEEP_ALL writer of it
// (so DDS itself loses nothing: every loss the file shows is the one the test makes).
class RecorderLoss : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = rover::testing::FreshDomainId();
    dir_ = fs::temp_directory_path() / ("recorder_loss_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    recorder_.reset();
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  void Start(std::size_t queue_max_messages) {
    auto participant = rover::record::CreateDisabledParticipant(Options(domain_, "recorder_loss"));
    ASSERT_TRUE(participant.ok()) << participant.status().ToString();
    recorder_participant_ = std::move(participant).value();
    rover::record::RecorderOptions options;
    options.output_path = (dir_ / "loss.mcap").string();
    options.queue_max_messages = queue_max_messages;
    auto recorder = rover::record::Recorder::Create(*recorder_participant_, options);
    ASSERT_TRUE(recorder.ok()) << recorder.status().ToString();
    recorder_ = std::move(recorder).value();
    auto publisher = rover::dds::Participant::Create(Options(domain_, "recorder_loss_publisher"));
    ASSERT_TRUE(publisher.ok()) << publisher.status().ToString();
    publisher_ = std::move(publisher).value();
    rover::topics::QosSpec spec;
    spec.reliability = rover::topics::Reliability::kReliable;
    spec.heartbeat_period_s = 0.05;
    auto qos = rover::dds::WriterQos(spec);
    qos.history().kind = eprosima::fastdds::dds::KEEP_ALL_HISTORY_QOS;
    qos.resource_limits().max_samples = 10000;
    qos.resource_limits().max_instances = 1;
    qos.resource_limits().max_samples_per_instance = 10000;
    auto writer = rover::dds::Writer<rover::msg::VehicleStatePubSubType>::Create(*publisher_,
                                                                                 rover::topics::kState, qos);
    ASSERT_TRUE(writer.ok()) << writer.status().ToString();
    writer_ = std::move(writer).value();
    ASSERT_TRUE(writer_->WaitForReaders(1, std::chrono::seconds(20)));
  }

  void Publish(std::uint64_t seq) {
    rover::msg::VehicleState state;
    state.vehicle_id("rover-loss");
    state.seq(seq);
    ASSERT_TRUE(writer_->Write(state));
  }

  // Stops the recorder once every sample is acknowledged; the file's loss record.
  rover::record::TopicLoss StopAndReadLoss() {
    EXPECT_TRUE(writer_->WaitForAcknowledgments(std::chrono::seconds(20)));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    EXPECT_TRUE(recorder_->Stop().ok());
    rover::mcap::Reader reader;
    EXPECT_TRUE(reader.Open((dir_ / "loss.mcap").string()).ok());
    for (const auto& m : reader.metadata()) {
      if (m.name != rover::record::kLossMetadataName) continue;
      const auto parsed = rover::record::ParseLossMetadata(m);
      const auto it = parsed.find("rt/rover/state");
      if (it != parsed.end()) return it->second;
    }
    ADD_FAILURE() << "no loss record for rt/rover/state";
    return {};
  }

  int domain_ = 0;
  fs::path dir_;
  std::unique_ptr<rover::dds::Participant> recorder_participant_;
  std::unique_ptr<rover::record::Recorder> recorder_;
  std::unique_ptr<rover::dds::Participant> publisher_;
  std::unique_ptr<rover::dds::Writer<rover::msg::VehicleStatePubSubType>> writer_;
};

TEST_F(RecorderLoss, TheFilesSeqGapsEqualTheSamplesThePublisherSkipped) {
  ASSERT_NO_FATAL_FAILURE(Start(/*queue_max_messages=*/200000));
  std::uint64_t skipped = 0;
  for (std::uint64_t seq = 1; seq <= 300; ++seq) {
    if (seq % 10 == 5 || (seq > 200 && seq < 208)) {
      ++skipped;  // 30 singles and one run of 7 (201..207; 205 counted once)
      continue;
    }
    ASSERT_NO_FATAL_FAILURE(Publish(seq));
    if (seq % 50 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const rover::record::TopicLoss loss = StopAndReadLoss();
  EXPECT_EQ(loss.seq_gaps, skipped);
  EXPECT_EQ(loss.queue_dropped, 0u);
  EXPECT_EQ(loss.dds_lost, 0u);
  const auto topics = recorder_->Topics();
  ASSERT_EQ(topics.size(), 1u);
  EXPECT_EQ(topics[0].loss.seq_gaps, skipped);
  EXPECT_EQ(topics[0].messages, 300u - skipped);
}

TEST_F(RecorderLoss, ARecorderThatFallsBehindCountsWhatItDroppedInTheFile) {
  // A queue of 4 samples: a burst overflows it before the writer thread drains it.
  ASSERT_NO_FATAL_FAILURE(Start(/*queue_max_messages=*/4));
  constexpr std::uint64_t kBurst = 3000;
  for (std::uint64_t seq = 1; seq <= kBurst; ++seq) ASSERT_NO_FATAL_FAILURE(Publish(seq));
  ASSERT_TRUE(writer_->WaitForAcknowledgments(std::chrono::seconds(20)));
  // One more after the queue drained, so that every drop lies between two written samples.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_NO_FATAL_FAILURE(Publish(kBurst + 1));
  const rover::record::TopicLoss loss = StopAndReadLoss();
  const auto stats = recorder_->Stats();
  EXPECT_GT(stats.dropped, 0u) << "the burst never overflowed the queue";
  std::printf("burst of %llu: %llu written, %llu dropped at the queue, %llu seq gaps in the file\n",
              static_cast<unsigned long long>(kBurst + 1), static_cast<unsigned long long>(stats.written),
              static_cast<unsigned long long>(stats.dropped), static_cast<unsigned long long>(loss.seq_gaps));
  EXPECT_EQ(stats.received, kBurst + 1);
  EXPECT_EQ(stats.written + stats.dropped, stats.received);
  EXPECT_EQ(loss.queue_dropped, stats.dropped);
  // Each dropped sample is also a missing seq in the file.
  EXPECT_EQ(loss.seq_gaps, stats.dropped);
  EXPECT_EQ(stats.lost, loss.queue_dropped + loss.seq_gaps);
}

}  // namespace
