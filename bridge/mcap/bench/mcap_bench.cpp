// Writer throughput for 100-byte messages, chunked + indexed with compression none /
// zstd / lz4, side by side with a plain sequential fwrite of the same bytes; and reader
// throughput over such files (1 MiB chunks), indexed (file order) and time-ordered,
// each next to a plain sequential read of the same file. Files go to /tmp (page cache;
// no fsync); writer rates are per wall-clock second (UseRealTime), since file I/O is
// part of what is measured. Numbers: docs/BENCHMARKS.md.
#include <benchmark/benchmark.h>

#include <fcntl.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "rover/mcap/reader.hpp"
#include "rover/mcap/writer.hpp"

namespace rover::mcap {
namespace {

constexpr std::size_t kPayloadBytes = 100;
constexpr int kMessagesPerIteration = 100000;
constexpr int kChannels = 8;

// Realistic-ish payloads: CDR header plus a mix of slowly varying doubles and noise,
// so zstd / lz4 have something (but not everything) to compress.
std::vector<std::vector<std::byte>> Payloads() {
  std::mt19937 rng(1234);
  std::vector<std::vector<std::byte>> out(256, std::vector<std::byte>(kPayloadBytes));
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i][1] = std::byte{1};
    for (std::size_t k = 4; k < kPayloadBytes; ++k) {
      out[i][k] = (k % 8 < 5) ? static_cast<std::byte>(k + i / 16) : static_cast<std::byte>(rng() & 0xFF);
    }
  }
  return out;
}

std::string PathFor(const char* name) { return std::string("/tmp/mcap_bench_") + name + ".mcap"; }

void WriteFile(const std::string& path, Compression compression,
               const std::vector<std::vector<std::byte>>& payloads, int messages = kMessagesPerIteration) {
  Writer writer;
  WriterOptions options;
  options.compression = compression;
  if (!writer.Open(path, options).ok()) std::abort();
  std::vector<std::uint16_t> channels;
  for (int c = 0; c < kChannels; ++c) {
    const auto schema =
        writer.AddSchema({0, "bench::Msg" + std::to_string(c), "omgidl", "struct Msg { octet d[96]; };"});
    channels.push_back(
        writer.AddChannel({0, schema.value(), "/bench/" + std::to_string(c), "cdr", {}}).value());
  }
  Timestamp t = 1'700'000'000'000'000'000ULL;
  for (int i = 0; i < messages; ++i) {
    const auto& p = payloads[static_cast<std::size_t>(i) & 255u];
    t += 100'000;  // 10 kHz
    const Status s = writer.Write({channels[static_cast<std::size_t>(i % kChannels)],
                                   static_cast<std::uint32_t>(i), t, t - 500, p.data(), p.size()});
    if (!s.ok()) std::abort();
  }
  if (!writer.Close().ok()) std::abort();
}

void BM_WriteMcap(benchmark::State& state, Compression compression, const char* name) {
  const auto payloads = Payloads();
  const std::string path = PathFor(name);
  for (auto _ : state) WriteFile(path, compression, payloads);
  state.SetItemsProcessed(state.iterations() * kMessagesPerIteration);
  state.SetBytesProcessed(state.iterations() * kMessagesPerIteration *
                          static_cast<std::int64_t>(kPayloadBytes));
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f != nullptr) {
    std::fseek(f, 0, SEEK_END);
    state.counters["file_MB"] = static_cast<double>(std::ftell(f)) / 1e6;
    std::fclose(f);
  }
}

// The floor: the same payload bytes written sequentially with fwrite, no framing.
void BM_WritePlainFwrite(benchmark::State& state) {
  const auto payloads = Payloads();
  const std::string path = PathFor("plain");
  for (auto _ : state) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    std::setvbuf(f, nullptr, _IOFBF, 1 << 20);
    for (int i = 0; i < kMessagesPerIteration; ++i) {
      const auto& p = payloads[static_cast<std::size_t>(i) & 255u];
      std::fwrite(p.data(), 1, p.size(), f);
    }
    std::fclose(f);
  }
  state.SetItemsProcessed(state.iterations() * kMessagesPerIteration);
  state.SetBytesProcessed(state.iterations() * kMessagesPerIteration *
                          static_cast<std::int64_t>(kPayloadBytes));
  std::remove(path.c_str());
}

// [ns] of this thread's CPU time: on a machine shared with other jobs, wall time also
// holds the time other processes had the core.
double ThreadCpuNs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
}
double WallNs() {
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// The floor: the file read front to back with read(2) into a 1 MiB buffer, touching
// every cache line (what any reader must at least pay to see the bytes).
std::uint64_t PlainRead(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) std::abort();
  static std::vector<std::uint64_t> buffer((1u << 20) / 8);
  std::uint64_t sum = 0;
  for (;;) {
    const ssize_t n = ::read(fd, buffer.data(), buffer.size() * 8);
    if (n <= 0) break;
    for (std::size_t i = 0; i < static_cast<std::size_t>(n) / 8; i += 8) sum += buffer[i];
  }
  ::close(fd);
  return sum;
}

// Reads of a file of kReadMessages 100-byte messages (larger than the caches), each
// iteration timed next to the plain read of the same file: floor_ratio is
// read time / plain read time (CPU time of this thread), Mmsgps_cpu the messages per
// CPU second. Manual time = the read's wall time.
constexpr int kReadMessages = 1000000;

void BM_ReadMcap(benchmark::State& state, Compression compression, ReadOrder order, bool crcs,
                 const char* name) {
  const std::string path = PathFor((std::string("read_") + name).c_str());
  WriteFile(path, compression, Payloads(), kReadMessages);
  double read_cpu = 0.0;
  double plain_cpu = 0.0;
  std::uint64_t messages = 0;
  for (auto _ : state) {
    const double p0 = ThreadCpuNs();
    benchmark::DoNotOptimize(PlainRead(path));
    const double p1 = ThreadCpuNs();
    const double w0 = WallNs();
    Reader reader;
    ReaderOptions reader_options;
    reader_options.verify_chunk_crcs = crcs;
    if (!reader.Open(path, reader_options).ok()) std::abort();
    std::uint64_t bytes = 0;
    ReadMessagesOptions options;
    options.order = order;
    const Status s = reader.ReadMessages(options, [&](const MessageView& m) {
      bytes += m.message.data_size;
      return true;
    });
    if (!s.ok() || bytes != std::uint64_t{kReadMessages} * kPayloadBytes) std::abort();
    const double t1 = ThreadCpuNs();
    state.SetIterationTime((WallNs() - w0) * 1e-9);
    read_cpu += t1 - p1;
    plain_cpu += p1 - p0;
    messages += kReadMessages;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(messages));
  state.counters["floor_ratio"] = plain_cpu > 0.0 ? read_cpu / plain_cpu : 0.0;
  state.counters["Mmsgps_cpu"] = read_cpu > 0.0 ? static_cast<double>(messages) / read_cpu * 1e3 : 0.0;
  std::remove(path.c_str());
}

BENCHMARK(BM_WritePlainFwrite)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_WriteMcap, none, Compression::kNone, "none")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_WriteMcap, zstd, Compression::kZstd, "zstd")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_WriteMcap, lz4, Compression::kLz4, "lz4")->Unit(benchmark::kMillisecond)->UseRealTime();
#define ROVER_READ_BENCH(label, compression, order, crcs)                 \
  BENCHMARK_CAPTURE(BM_ReadMcap, label, compression, order, crcs, #label) \
      ->Unit(benchmark::kMillisecond)                                     \
      ->UseManualTime()
ROVER_READ_BENCH(none_indexed, Compression::kNone, ReadOrder::kFile, false);
ROVER_READ_BENCH(none_time_ordered, Compression::kNone, ReadOrder::kLogTime, false);
ROVER_READ_BENCH(none_time_ordered_crc, Compression::kNone, ReadOrder::kLogTime, true);
ROVER_READ_BENCH(zstd_indexed, Compression::kZstd, ReadOrder::kFile, false);
ROVER_READ_BENCH(zstd_time_ordered, Compression::kZstd, ReadOrder::kLogTime, false);
ROVER_READ_BENCH(zstd_time_ordered_crc, Compression::kZstd, ReadOrder::kLogTime, true);
ROVER_READ_BENCH(lz4_indexed, Compression::kLz4, ReadOrder::kFile, false);
ROVER_READ_BENCH(lz4_time_ordered, Compression::kLz4, ReadOrder::kLogTime, false);
ROVER_READ_BENCH(lz4_time_ordered_crc, Compression::kLz4, ReadOrder::kLogTime, true);

}  // namespace
}  // namespace rover::mcap

BENCHMARK_MAIN();
