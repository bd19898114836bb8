// Camera-sized traffic for the recorder's throughput and memory measurements
// (bench/record_bench, the snapshot soak test): N topics rt/bench/blob_<i> of type
// bench::Blob (raw bytes the contract does not know), each a payload of K KiB at R Hz
// for S seconds, from a reliable writer that keeps one second of samples. The payload is
// seeded pseudo-random bytes (compression gains nothing), its first 8 bytes after the CDR
// header the sample's number. Prints one JSON line when done:
//   {"published":1200,"refused":0,"bytes":1258291200,"seconds":10.01,"late_ticks":0}
// With --listen it is the reference subscriber instead: reliable raw readers of the same
// topics that only count what they take (and what DDS reports lost), until no sample
// came for 2 s after the first:
//   {"received":1200,"lost":0,"bytes":1258291200}
#include <CLI/CLI.hpp>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "rover/common/log.hpp"
#include "rover/dds/participant.hpp"
#include "rover/dds/qos.hpp"
#include "rover/dds/raw_reader.hpp"
#include "rover/dds/raw_writer.hpp"

namespace {

struct Args {
  int domain = -1;
  int topics = 4;
  double size_kib = 1024.0;
  double rate_hz = 30.0;
  double seconds = 10.0;
  int wait_readers = 1;
  unsigned seed = 1;
  bool listen = false;
};

eprosima::fastdds::dds::DataWriterQos BlobQos(const Args& a) {
  rover::topics::QosSpec spec;
  spec.reliability = rover::topics::Reliability::kReliable;
  spec.history_depth = std::max(2, static_cast<int>(a.rate_hz));  // one second of samples
  spec.heartbeat_period_s = 0.05;
  return rover::dds::WriterQos(spec);
}

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// The reference subscriber: what DDS alone delivers of the same traffic.
int Listen(rover::dds::Participant& participant, const Args& a) {
  std::atomic<std::uint64_t> received{0}, lost{0}, bytes{0};
  std::atomic<std::int64_t> last_ns{0};
  eprosima::fastdds::dds::DataReaderQos qos = eprosima::fastdds::dds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  qos.history().kind = eprosima::fastdds::dds::KEEP_ALL_HISTORY_QOS;
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
  std::vector<std::unique_ptr<rover::dds::RawReader>> readers;
  for (int i = 0; i < a.topics; ++i) {
    auto reader = rover::dds::RawReader::Create(
        participant, "rt/bench/blob_" + std::to_string(i), "bench::Blob", false, qos,
        [&](rover::dds::RawSample& sample, const rover::dds::RawSampleInfo&) {
          received.fetch_add(1);
          bytes.fetch_add(sample.bytes.size());
          last_ns.store(NowNs());
        },
        {}, [&](int count) { lost.fetch_add(static_cast<std::uint64_t>(count)); });
    if (!reader.ok()) {
      std::fprintf(stderr, "blob_publisher: %s\n", reader.status().message().c_str());
      return 1;
    }
    readers.push_back(std::move(reader).value());
  }
  std::printf("listening\n");
  std::fflush(stdout);
  const auto idle = std::chrono::seconds(2);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::int64_t last = last_ns.load();
    if (last != 0 && NowNs() - last > std::chrono::nanoseconds(idle).count()) break;
  }
  readers.clear();
  std::printf("{\"received\":%llu,\"lost\":%llu,\"bytes\":%llu}\n",
              static_cast<unsigned long long>(received.load()), static_cast<unsigned long long>(lost.load()),
              static_cast<unsigned long long>(bytes.load()));
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"blob publisher: camera-sized raw samples on N topics at a rate"};
  Args a;
  app.add_option("--domain", a.domain, "DDS domain id")->required();
  app.add_option("--topics", a.topics, "topics rt/bench/blob_<i>")->check(CLI::Range(1, 64));
  app.add_option("--size-kib", a.size_kib, "[KiB] payload per sample")->check(CLI::Range(0.01, 65536.0));
  app.add_option("--rate", a.rate_hz, "[Hz] per topic")->check(CLI::Range(0.1, 10000.0));
  app.add_option("--seconds", a.seconds, "[s] of publishing")->check(CLI::Range(0.1, 86400.0));
  app.add_option("--wait-readers", a.wait_readers, "readers each writer waits for first");
  app.add_option("--seed", a.seed, "payload seed");
  app.add_flag("--listen", a.listen, "be the reference subscriber (counts only) for at most --seconds");
  CLI11_PARSE(app, argc, argv);
  rover::log::Init("blob_publisher");

  rover::dds::ParticipantOptions options;
  options.domain_id = a.domain;
  options.name = "blob_publisher";
  auto participant = rover::dds::Participant::Create(options);
  if (!participant.ok()) {
    std::fprintf(stderr, "blob_publisher: %s\n", participant.status().message().c_str());
    return 1;
  }
  if (a.listen) return Listen(**participant, a);
  std::vector<std::unique_ptr<rover::dds::RawWriter>> writers;
  for (int i = 0; i < a.topics; ++i) {
    auto writer = rover::dds::RawWriter::Create(**participant, "rt/bench/blob_" + std::to_string(i),
                                                "bench::Blob", false, BlobQos(a));
    if (!writer.ok()) {
      std::fprintf(stderr, "blob_publisher: %s\n", writer.status().message().c_str());
      return 1;
    }
    writers.push_back(std::move(writer).value());
  }
  for (const auto& w : writers) {
    if (!w->WaitForReaders(a.wait_readers, std::chrono::seconds(30))) {
      std::fprintf(stderr, "blob_publisher: no reader matched within 30 s\n");
      return 3;
    }
  }
  std::printf("matched\n");
  std::fflush(stdout);

  rover::dds::RawSample sample;
  const auto payload = static_cast<std::size_t>(a.size_kib * 1024.0);
  sample.bytes.resize(4 + payload);
  sample.bytes[1] = std::byte{1};  // little-endian CDR encapsulation header
  std::mt19937_64 random(a.seed);
  for (std::size_t k = 4; k < sample.bytes.size(); ++k) sample.bytes[k] = static_cast<std::byte>(random());
  using Clock = std::chrono::steady_clock;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / a.rate_hz));
  const auto ticks = static_cast<std::uint64_t>(a.seconds * a.rate_hz);
  std::uint64_t published = 0, refused = 0, late = 0, number = 0;
  const auto start = Clock::now();
  for (std::uint64_t tick = 0; tick < ticks; ++tick) {
    const auto due = start + period * static_cast<long>(tick);
    if (Clock::now() > due + period) ++late;
    std::this_thread::sleep_until(due);
    for (const auto& w : writers) {
      ++number;
      if (payload >= 8) std::memcpy(sample.bytes.data() + 4, &number, sizeof(number));
      if (w->Write(sample)) {
        ++published;
      } else {
        ++refused;
      }
    }
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  for (const auto& w : writers) (void)w->WaitForAcknowledgments(std::chrono::seconds(30));
  std::printf("{\"published\":%llu,\"refused\":%llu,\"bytes\":%llu,\"seconds\":%.3f,\"late_ticks\":%llu}\n",
              static_cast<unsigned long long>(published), static_cast<unsigned long long>(refused),
              static_cast<unsigned long long>(published * sample.bytes.size()), seconds,
              static_cast<unsigned long long>(late));
  std::fflush(stdout);
  return refused == 0 ? 0 : 1;
}
