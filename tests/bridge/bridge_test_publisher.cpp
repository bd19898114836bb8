// A publisher for the bridge tests: VehicleState samples with known field values
// (bridge_test_values.hpp) at a given rate and count, optionally a transient-local
// EmergencyStop published before any reader exists (late-joiner check) and a topic
// whose type the contract does not know (raw bytes under a made-up type name).
#include <CLI/CLI.hpp>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <thread>
#include <vector>

#include "bridge_test_values.hpp"
#include "rover/common/log.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/dds/participant.hpp"
#include "rover/dds/qos.hpp"
#include "rover/dds/raw_writer.hpp"
#include "rover/idl/topics.hpp"
#include "rover_msgsPubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;

namespace {

// The test's own QoS, not the contract's (--reliable, --keep-all), through the stack's
// mapping: a QosSpec of depth 1, then KEEP_ALL on top when asked.
fdds::DataWriterQos Qos(bool reliable, bool transient_local, bool keep_all) {
  rover::topics::QosSpec spec;
  spec.reliability =
      reliable ? rover::topics::Reliability::kReliable : rover::topics::Reliability::kBestEffort;
  spec.durability =
      transient_local ? rover::topics::Durability::kTransientLocal : rover::topics::Durability::kVolatile;
  spec.history_depth = 1;
  // At 10 kHz a sample lost in a transport queue stalls an in-order reliable reader
  // until the next heartbeat makes it NACK; Fast DDS's default period is 3 s.
  spec.heartbeat_period_s = 0.05;
  fdds::DataWriterQos qos = rover::dds::WriterQos(spec);
  if (keep_all) {
    qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    qos.resource_limits().max_samples = 100000;
    qos.resource_limits().max_instances = 1;
    qos.resource_limits().max_samples_per_instance = 100000;
    qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(5.0);
  }
  return qos;
}

std::int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

struct Args {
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
};

void AddOptions(CLI::App& app, Args* a) {
  app.add_option("--domain", a->domain, "DDS domain id")->required();
  app.add_option("--count", a->count, "VehicleState samples")->check(CLI::NonNegativeNumber);
  app.add_option("--rate", a->rate_hz, "[Hz]")->check(CLI::PositiveNumber);
  app.add_flag("--reliable", a->reliable, "reliable state writer (the contract's is best effort)");
  app.add_flag("--keep-all", a->keep_all,
               "KEEP_ALL history on the state writer (write blocks, never overwrites)");
  app.add_flag("--estop", a->estop, "publish one transient-local EmergencyStop first");
  app.add_flag("--unknown", a->unknown,
               std::string("also publish raw samples typed ") + rover::bridge_test::kUnknownType);
  app.add_option("--wait-readers", a->wait_readers, "readers each writer waits for before publishing");
  app.add_option("--match-timeout", a->match_timeout_s, "[s]");
  app.add_option("--linger", a->linger_s, "[s] stay after the last sample");
}

// The test's writers; estop and unknown only when asked for.
struct Writers {
  std::unique_ptr<rover::dds::Writer<rover::msg::EmergencyStopPubSubType>> estop;
  std::unique_ptr<rover::dds::Writer<rover::msg::VehicleStatePubSubType>> state;
  std::unique_ptr<rover::dds::RawWriter> unknown;
};

// Creates the writers; the e-stop is published at once, before any reader exists.
rover::Status CreateWriters(rover::dds::Participant& participant, const Args& a, Writers* w) {
  if (a.estop) {
    ROVER_ASSIGN_OR_RETURN(w->estop, rover::dds::Writer<rover::msg::EmergencyStopPubSubType>::Create(
                                         participant, rover::topics::kEstop, Qos(true, true, false)));
    rover::msg::EmergencyStop e;
    e.vehicle_id(rover::bridge_test::kVehicleId);
    e.stamp_ns(WallNs());
    e.seq(7);
    e.operator_id("bridge-test");
    e.engaged(true);
    e.reason("latched before the recorder started");
    if (!w->estop->Write(e)) return rover::Status(rover::StatusCode::kUnavailable, "the e-stop was refused");
    std::printf("estop published\n");
    std::fflush(stdout);
  }
  ROVER_ASSIGN_OR_RETURN(w->state,
                         rover::dds::Writer<rover::msg::VehicleStatePubSubType>::Create(
                             participant, rover::topics::kState, Qos(a.reliable, false, a.keep_all)));
  if (a.unknown) {
    ROVER_ASSIGN_OR_RETURN(w->unknown, rover::dds::RawWriter::Create(
                                           participant, rover::bridge_test::kUnknownTopic,
                                           rover::bridge_test::kUnknownType, false, Qos(true, false, true)));
  }
  return rover::Status::Ok();
}

// Whether the state writer (and the unknown one) matched enough readers in time.
bool WaitForReaders(const Writers& w, const Args& a) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                             std::chrono::duration<double>(a.match_timeout_s));
  const auto left = [&deadline] {
    return std::chrono::duration_cast<std::chrono::milliseconds>(
        std::max(deadline - std::chrono::steady_clock::now(), std::chrono::steady_clock::duration::zero()));
  };
  if (!w.state->WaitForReaders(a.wait_readers, left())) return false;
  return w.unknown == nullptr || w.unknown->WaitForReaders(a.wait_readers, left());
}

// The samples at the rate; returns how many writes DDS refused.
int Publish(const Writers& w, const Args& a) {
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / a.rate_hz));
  const auto start = std::chrono::steady_clock::now();
  int failed = 0;
  rover::dds::RawSample raw;
  for (int i = 1; i <= a.count; ++i) {
    // Paced in 1 ms steps (ten samples per step at 10 kHz): a sleep per 100 us sample
    // costs more than the write on a loaded host, and late wake-ups turn into bursts anyway.
    const auto due = start + period * (i - 1);
    if (due > std::chrono::steady_clock::now() + std::chrono::milliseconds(1) ||
        period > std::chrono::milliseconds(1)) {
      std::this_thread::sleep_until(due);
    }
    const auto seq = static_cast<std::uint64_t>(i);
    rover::msg::VehicleState s = rover::bridge_test::StateSample(seq, WallNs());
    if (!w.state->Write(s)) ++failed;
    if (w.unknown != nullptr && i % 10 == 0) {
      // Raw CDR: little-endian encapsulation header, then the seq as uint64.
      raw.bytes.assign(4 + 8, std::byte{0});
      raw.bytes[1] = std::byte{1};
      std::memcpy(raw.bytes.data() + 4, &seq, sizeof(seq));
      if (!w.unknown->Write(raw)) ++failed;
    }
  }
  return failed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bridge test publisher: VehicleState with known values at a rate"};
  Args args;
  AddOptions(app, &args);
  CLI11_PARSE(app, argc, argv);
  rover::log::Init("bridge_test_publisher");

  rover::dds::ParticipantOptions options;
  options.domain_id = args.domain;
  options.name = "bridge_test_publisher";
  auto participant_created = rover::dds::Participant::Create(options);
  if (!participant_created.ok()) {
    ROVER_LOG_ERROR("{}", participant_created.status().message());
    return 1;
  }
  auto participant = std::move(participant_created).value();
  Writers writers;
  if (const rover::Status s = CreateWriters(*participant, args, &writers); !s.ok()) {
    ROVER_LOG_ERROR("{}", s.message());
    return 1;
  }
  if (!WaitForReaders(writers, args)) {
    ROVER_LOG_ERROR("no reader matched within {} s", args.match_timeout_s);
    return 3;
  }
  std::printf("matched\n");
  std::fflush(stdout);

  const auto start = std::chrono::steady_clock::now();
  const int failed = Publish(writers, args);
  const double send_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  constexpr std::chrono::seconds kAckTimeout(30);
  if (writers.estop) (void)writers.estop->WaitForAcknowledgments(kAckTimeout);
  (void)writers.state->WaitForAcknowledgments(kAckTimeout);
  if (writers.unknown) (void)writers.unknown->WaitForAcknowledgments(kAckTimeout);
  const double acked_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("published %d failed %d in %.2f s (%.0f Hz achieved), all acknowledged after %.2f s\n",
              args.count, failed, send_s, send_s > 0.0 ? args.count / send_s : 0.0, acked_s);
  std::fflush(stdout);
  std::this_thread::sleep_for(std::chrono::duration<double>(args.linger_s));
  return failed == 0 ? 0 : 1;
}
