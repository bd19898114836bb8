// Writer throughput for 100-byte messages, chunked + indexed with compression none /
// zstd / lz4, side by side with a plain sequential fwrite of the same bytes; and reader
// throughput over the files written. Files go to /tmp (page cache; no fsync); rates are
// per wall-clock second (UseRealTime), since file I/O is part of what is measured.
#include <benchmark/benchmark.h>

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

void WriteFile(const std::string& path, Compression compression, const std::vector<std::vector<std::byte>>& payloads) {
  Writer writer;
  WriterOptions options;
  options.compression = compression;
  if (!writer.Open(path, options).ok()) std::abort();
  std::vector<std::uint16_t> channels;
  for (int c = 0; c < kChannels; ++c) {
    const auto schema = writer.AddSchema({0, "bench::Msg" + std::to_string(c), "omgidl", "struct Msg { octet d[96]; };"});
    channels.push_back(writer.AddChannel({0, schema.value(), "/bench/" + std::to_string(c), "cdr", {}}).value());
  }
  Timestamp t = 1'700'000'000'000'000'000ULL;
  for (int i = 0; i < kMessagesPerIteration; ++i) {
    const auto& p = payloads[static_cast<std::size_t>(i) & 255u];
    t += 100'000;  // 10 kHz
    const Status s = writer.Write({channels[static_cast<std::size_t>(i % kChannels)], static_cast<std::uint32_t>(i), t,
                                   t - 500, p.data(), p.size()});
    if (!s.ok()) std::abort();
  }
  if (!writer.Close().ok()) std::abort();
}

void BM_WriteMcap(benchmark::State& state, Compression compression, const char* name) {
  const auto payloads = Payloads();
  const std::string path = PathFor(name);
  for (auto _ : state) WriteFile(path, compression, payloads);
  state.SetItemsProcessed(state.iterations() * kMessagesPerIteration);
  state.SetBytesProcessed(state.iterations() * kMessagesPerIteration * static_cast<std::int64_t>(kPayloadBytes));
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
  state.SetBytesProcessed(state.iterations() * kMessagesPerIteration * static_cast<std::int64_t>(kPayloadBytes));
  std::remove(path.c_str());
}

void BM_ReadMcap(benchmark::State& state, Compression compression, const char* name) {
  const std::string path = PathFor(name);
  WriteFile(path, compression, Payloads());
  for (auto _ : state) {
    Reader reader;
    if (!reader.Open(path).ok()) std::abort();
    std::uint64_t bytes = 0;
    const Status s = reader.ReadMessages({}, [&](const MessageView& m) {
      bytes += m.message.data_size;
      return true;
    });
    if (!s.ok()) std::abort();
    benchmark::DoNotOptimize(bytes);
  }
  state.SetItemsProcessed(state.iterations() * kMessagesPerIteration);
}

BENCHMARK(BM_WritePlainFwrite)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_WriteMcap, none, Compression::kNone, "none")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_WriteMcap, zstd, Compression::kZstd, "zstd")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_WriteMcap, lz4, Compression::kLz4, "lz4")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_ReadMcap, none, Compression::kNone, "none")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_ReadMcap, zstd, Compression::kZstd, "zstd")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_ReadMcap, lz4, Compression::kLz4, "lz4")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace rover::mcap

BENCHMARK_MAIN();
