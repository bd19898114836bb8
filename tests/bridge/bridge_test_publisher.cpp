// A publisher for the bridge tests: VehicleState samples with known field values
// (bridge_test_values.hpp) at a given rate and count, optionally a transient-local
// EmergencyStop published before any reader exists (late-joiner check) and a topic
// whose type the contract does not know (raw bytes under a made-up type name).
#include <CLI/CLI.hpp>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <thread>
#include <vector>

#include "bridge_test_values.hpp"
#include "rover/common/log.hpp"
#include "rover/dds/participant.hpp"
#include "rover/idl/topics.hpp"
#include "rover/dds/raw_type.hpp"
#include "rover_msgsPubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;

namespace {

struct MatchListener final : fdds::DataWriterListener {
  void on_publication_matched(fdds::DataWriter* /*writer*/,
                              const fdds::PublicationMatchedStatus& s) override {
    matched.store(s.current_count);
  }
  std::atomic<int> matched{0};
};

struct Output {
  fdds::DataWriter* writer = nullptr;
  std::unique_ptr<MatchListener> listener = std::make_unique<MatchListener>();
};

fdds::DataWriterQos Qos(bool reliable, bool transient_local, bool keep_all) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind =
      transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  if (keep_all) {
    qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    qos.resource_limits().max_samples = 100000;
    qos.resource_limits().max_instances = 1;
    qos.resource_limits().max_samples_per_instance = 100000;
    qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(5.0);
  } else {
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = 1;
  }
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  if (reliable) {
    // At 10 kHz a sample lost in a transport queue stalls an in-order reliable reader
    // until the next heartbeat makes it NACK; Fast DDS's default period is 3 s.
    qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0.05);
  }
  return qos;
}

std::int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bridge test publisher: VehicleState with known values at a rate"};
  int domain = -1;
  int count = 100;
  double rate_hz = 50.0;
  bool reliable = false;
  bool keep_all = false;
  bool estop = false;
  bool unknown = false;
  int wait_readers = 1;
  double match_timeout_s = 20.0;
  double linger_s = 0.5;
  app.add_option("--domain", domain, "DDS domain id")->required();
  app.add_option("--count", count, "VehicleState samples")->check(CLI::NonNegativeNumber);
  app.add_option("--rate", rate_hz, "[Hz]")->check(CLI::PositiveNumber);
  app.add_flag("--reliable", reliable, "reliable state writer (the contract's is best effort)");
  app.add_flag("--keep-all", keep_all,
               "KEEP_ALL history on the state writer (write blocks, never overwrites)");
  app.add_flag("--estop", estop, "publish one transient-local EmergencyStop first");
  app.add_flag("--unknown", unknown,
               std::string("also publish raw samples typed ") + rover::bridge_test::kUnknownType);
  app.add_option("--wait-readers", wait_readers, "readers each writer waits for before publishing");
  app.add_option("--match-timeout", match_timeout_s, "[s]");
  app.add_option("--linger", linger_s, "[s] stay after the last sample");
  CLI11_PARSE(app, argc, argv);
  rover::log::Init("bridge_test_publisher");

  rover::dds::ParticipantOptions options;
  options.domain_id = domain;
  options.name = "bridge_test_publisher";
  auto participant_created = rover::dds::Participant::Create(options);
  if (!participant_created.ok()) {
    ROVER_LOG_ERROR("{}", participant_created.status().message());
    return 1;
  }
  auto participant = std::move(participant_created).value();
  auto* publisher = participant->publisher();

  Output estop_out;
  if (estop) {
    auto* topic = participant->GetTopic(std::string(rover::topics::kEstop.name),
                                        new rover::msg::EmergencyStopPubSubType());
    estop_out.writer = publisher->create_datawriter(topic, Qos(true, true, false), estop_out.listener.get());
    if (topic == nullptr || estop_out.writer == nullptr) return 1;
    rover::msg::EmergencyStop e;
    e.vehicle_id(rover::bridge_test::kVehicleId);
    e.stamp_ns(WallNs());
    e.seq(7);
    e.operator_id("bridge-test");
    e.engaged(true);
    e.reason("latched before the recorder started");
    if (!estop_out.writer->write(&e)) return 1;
    std::printf("estop published\n");
    std::fflush(stdout);
  }

  Output state_out;
  {
    auto* topic = participant->GetTopic(std::string(rover::topics::kState.name),
                                        new rover::msg::VehicleStatePubSubType());
    if (topic == nullptr) return 1;
    state_out.writer =
        publisher->create_datawriter(topic, Qos(reliable, false, keep_all), state_out.listener.get());
    if (state_out.writer == nullptr) return 1;
  }
  Output unknown_out;
  if (unknown) {
    auto* topic = participant->GetTopic(rover::bridge_test::kUnknownTopic,
                                        new rover::dds::RawType(rover::bridge_test::kUnknownType, false));
    if (topic == nullptr) return 1;
    unknown_out.writer =
        publisher->create_datawriter(topic, Qos(true, false, true), unknown_out.listener.get());
    if (unknown_out.writer == nullptr) return 1;
  }

  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                             std::chrono::duration<double>(match_timeout_s));
  for (Output* out : {&state_out, &unknown_out}) {
    if (out->writer == nullptr) continue;
    while (out->listener->matched.load() < wait_readers) {
      if (std::chrono::steady_clock::now() > deadline) {
        ROVER_LOG_ERROR("no reader matched within {} s", match_timeout_s);
        return 3;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  std::printf("matched\n");
  std::fflush(stdout);

  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / rate_hz));
  const auto start = std::chrono::steady_clock::now();
  int failed = 0;
  rover::dds::RawSample raw;
  for (int i = 1; i <= count; ++i) {
    // Paced in 1 ms steps (ten samples per step at 10 kHz): a sleep per 100 us sample
    // costs more than the write on a loaded host, and late wake-ups turn into bursts anyway.
    const auto due = start + period * (i - 1);
    if (due > std::chrono::steady_clock::now() + std::chrono::milliseconds(1) ||
        period > std::chrono::milliseconds(1)) {
      std::this_thread::sleep_until(due);
    }
    const auto seq = static_cast<std::uint64_t>(i);
    rover::msg::VehicleState s = rover::bridge_test::StateSample(seq, WallNs());
    if (!state_out.writer->write(&s)) ++failed;
    if (unknown_out.writer != nullptr && i % 10 == 0) {
      // Raw CDR: little-endian encapsulation header, then the seq as uint64.
      raw.bytes.assign(4 + 8, std::byte{0});
      raw.bytes[1] = std::byte{1};
      std::memcpy(raw.bytes.data() + 4, &seq, sizeof(seq));
      if (!unknown_out.writer->write(&raw)) ++failed;
    }
  }
  const double send_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (Output* out : {&estop_out, &state_out, &unknown_out}) {
    if (out->writer != nullptr)
      (void)out->writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(30.0));
  }
  const double acked_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("published %d failed %d in %.2f s (%.0f Hz achieved), all acknowledged after %.2f s\n", count,
              failed, send_s, send_s > 0.0 ? count / send_s : 0.0, acked_s);
  std::fflush(stdout);
  std::this_thread::sleep_for(std::chrono::duration<double>(linger_s));
  for (Output* out : {&estop_out, &state_out, &unknown_out}) {
    if (out->writer != nullptr) {
      out->writer->set_listener(nullptr);
      publisher->delete_datawriter(out->writer);
    }
  }
  return failed == 0 ? 0 : 1;
}
