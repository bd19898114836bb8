// What rover-bridge record sustains with camera-sized messages, and what its snapshot
// memory costs over time (docs/BENCHMARKS.md "Recording from DDS"):
//
//   record_bench throughput [--topics 4] [--size-kib 1024] [--rates 30,60,90] [--seconds 10]
//   record_bench soak [--seconds 600] [--max-mib 64] [--window-s 10] [--factor 2]
//
// throughput: for each per-topic rate, blob_publisher (another process) sends N topics of
// K KiB at that rate to `rover-bridge record`; reported: MB/s recorded, drops (published -
// recorded, and the file's loss record), the recorder's CPU, and two references measured
// in the same run: this disk's own write floor (the same bytes written sequentially in
// 1 MiB write() calls, into the page cache as the recorder writes, and ending with an
// fdatasync) and raw DDS (blob_publisher --listen: the same traffic into readers that
// only count). The highest rate with zero drops is the result.
//
// soak: the recorder in snapshot mode alone with a memory bound B, fed `factor` x B per
// window (the bound is always full), a snapshot asked for every minute; the recorder's
// resident size sampled every second. Exit 1 if it ever exceeds B + 32 MiB.
#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "harness.hpp"
#include "process.hpp"
#include "rover/mcap/reader.hpp"
#include "rover/record/loss.hpp"

namespace {

namespace fs = std::filesystem;
using rover::testing::Process;
using Clock = std::chrono::steady_clock;

constexpr double kMiB = 1024.0 * 1024.0;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Floor {
  double buffered_mb_s = 0.0;
  double synced_mb_s = 0.0;
};

// The same bytes written sequentially in 1 MiB blocks: into the page cache, and ending
// with fdatasync; the best of three of each (the first write of a run pays for the
// kernel's page allocation, the next ones may not).
Floor MeasureDiskFloor(const fs::path& dir, std::uint64_t bytes) {
  Floor floor;
  std::vector<char> block(1 << 20, 'x');
  for (int pass = 0; pass < 6; ++pass) {
    const int synced = pass % 2;
    const fs::path path = dir / "floor.bin";
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) return floor;
    const auto t0 = Clock::now();
    for (std::uint64_t done = 0; done < bytes; done += block.size()) {
      if (::write(fd, block.data(), block.size()) < 0) break;
    }
    if (synced == 1) (void)::fdatasync(fd);
    const double s = Since(t0);
    ::close(fd);
    fs::remove(path);
    double& best = synced == 1 ? floor.synced_mb_s : floor.buffered_mb_s;
    best = std::max(best, static_cast<double>(bytes) / kMiB / s);
  }
  return floor;
}

struct Step {
  double rate_hz = 0.0;
  std::uint64_t published = 0;
  std::uint64_t recorded = 0;  // or, for the reference subscriber, received
  std::uint64_t lost = 0;      // the file's loss record, or what DDS reported lost
  double mb_s = 0.0;
  double cpu_percent = 0.0;
};

// A number after `key` in a JSON line (the tools' one-line reports).
double JsonNumber(const std::string& text, const std::string& key) {
  const auto at = text.rfind("\"" + key + "\":");
  return at == std::string::npos ? 0.0 : std::stod(text.substr(at + key.size() + 3));
}

struct ThroughputArgs {
  int topics = 4;
  double size_kib = 1024.0;
  std::vector<double> rates = {30.0};
  double seconds = 10.0;
  std::string compression = "none";
  std::string dir = "/tmp/record_bench";
};

// Published and recorded counts of one file, and the sum of its loss record.
void ReadRecording(const std::string& path, Step* step) {
  rover::mcap::Reader reader;
  if (!reader.Open(path).ok()) return;
  step->recorded = reader.statistics().message_count;
  for (const auto& m : reader.metadata()) {
    if (m.name != rover::record::kLossMetadataName) continue;
    for (const auto& [topic, loss] : rover::record::ParseLossMetadata(m)) step->lost += loss.Total();
  }
}

// One rate, into `rover-bridge record` or (reference) into blob_publisher --listen,
// which only counts: what DDS alone delivers on this machine.
Step RunStep(const ThroughputArgs& a, double rate_hz, bool reference) {
  Step step;
  step.rate_hz = rate_hz;
  const std::string domain = std::to_string(rover::testing::FreshDomainId());
  const std::string file = a.dir + "/throughput_" + std::to_string(static_cast<int>(rate_hz)) + ".mcap";
  rover::testing::ProcessOptions sink_options;
  sink_options.log_path = a.dir + (reference ? "/listener.log" : "/recorder.log");
  const std::vector<std::string> sink_argv =
      reference ? std::vector<std::string>{ROVER_BLOB_PUBLISHER, "--listen",
                                           "--domain",           domain,
                                           "--topics",           std::to_string(a.topics),
                                           "--seconds",          std::to_string(a.seconds + 120)}
                : std::vector<std::string>{ROVER_BRIDGE_BIN,
                                           "record",
                                           "--domain",
                                           domain,
                                           "-o",
                                           file,
                                           "--compression",
                                           a.compression,
                                           "--progress-interval",
                                           "0"};
  auto sink = Process::Start(sink_argv, sink_options);
  rover::testing::ProcessOptions publisher_options;
  publisher_options.log_path = a.dir + "/publisher.log";
  auto publisher = Process::Start(
      {ROVER_BLOB_PUBLISHER, "--domain", domain, "--topics", std::to_string(a.topics), "--size-kib",
       std::to_string(a.size_kib), "--rate", std::to_string(rate_hz), "--seconds", std::to_string(a.seconds)},
      publisher_options);
  if (!sink || !publisher) return step;
  const double cpu_start = rover::bench::CpuSeconds(sink->pid());
  (void)publisher->Wait(std::chrono::seconds(static_cast<int>(a.seconds) + 120));
  const std::string published = rover::testing::ReadFile(publisher->log_path());
  step.published = static_cast<std::uint64_t>(JsonNumber(published, "published"));
  const double seconds = std::max(JsonNumber(published, "seconds"), 0.001);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const double cpu_s = rover::bench::CpuSeconds(sink->pid()) - cpu_start;
  if (reference) {
    (void)sink->Wait(std::chrono::seconds(30));  // it stops 2 s after the last sample
    const std::string counted = rover::testing::ReadFile(sink->log_path());
    step.recorded = static_cast<std::uint64_t>(JsonNumber(counted, "received"));
    step.lost = static_cast<std::uint64_t>(JsonNumber(counted, "lost"));
  } else {
    sink->Signal(SIGINT);
    (void)sink->Wait(std::chrono::seconds(60));
    ReadRecording(file, &step);
    fs::remove(file);
  }
  step.mb_s = static_cast<double>(step.recorded) * a.size_kib / 1024.0 / seconds;
  step.cpu_percent = 100.0 * cpu_s / (seconds + 1.0);
  return step;
}

void PrintStep(const char* sink, const Step& s, const ThroughputArgs& a, const Floor& floor,
               double raw_mb_s) {
  const std::uint64_t drops = s.published > s.recorded ? s.published - s.recorded : 0;
  std::printf("%-9s %-8.0f %-9.0f %-10llu %-10llu %-7llu %-8.1f %-8.2f %-8.2f %-6.0f\n", sink, s.rate_hz,
              s.rate_hz * a.topics * a.size_kib / 1024.0, static_cast<unsigned long long>(s.published),
              static_cast<unsigned long long>(s.recorded),
              static_cast<unsigned long long>(std::max(drops, s.lost)), s.mb_s, s.mb_s / floor.synced_mb_s,
              raw_mb_s > 0.0 ? s.mb_s / raw_mb_s : 1.0, s.cpu_percent);
  std::fflush(stdout);
}

int RunThroughput(const ThroughputArgs& a) {
  fs::create_directories(a.dir);
  const double offered_max = a.rates.back() * a.topics * a.size_kib / 1024.0;
  const Floor floor = MeasureDiskFloor(a.dir, static_cast<std::uint64_t>(offered_max * a.seconds * kMiB));
  std::printf(
      "disk floor in %s: %.0f MB/s write() into the page cache, %.0f MB/s with fdatasync (%.0f MiB)\n",
      a.dir.c_str(), floor.buffered_mb_s, floor.synced_mb_s, offered_max * a.seconds);
  std::printf("%-9s %-8s %-9s %-10s %-10s %-7s %-8s %-8s %-8s %-6s\n", "sink", "rate_hz", "offered",
              "published", "taken", "lost", "MB/s", "x_synced", "x_raw", "cpu_%");
  double best = 0.0;
  double best_raw = 0.0;
  for (const double rate : a.rates) {
    const Step raw = RunStep(a, rate, /*reference=*/true);
    PrintStep("raw-dds", raw, a, floor, 0.0);
    const Step s = RunStep(a, rate, /*reference=*/false);
    PrintStep("recorder", s, a, floor, raw.mb_s);
    const bool clean = s.published > 0 && s.recorded == s.published && s.lost == 0;
    if (clean) best = std::max(best, s.mb_s);
    if (raw.published > 0 && raw.recorded == raw.published && raw.lost == 0)
      best_raw = std::max(best_raw, raw.mb_s);
  }
  std::printf(
      "highest zero-drop rate: recorder %.1f MB/s, raw DDS %.1f MB/s; the recorder at %.2fx the synced disk "
      "floor\n",
      best, best_raw, best / floor.synced_mb_s);
  return 0;
}

struct SoakArgs {
  double seconds = 600.0;
  double max_mib = 64.0;
  double window_s = 10.0;
  double factor = 2.0;
  std::string dir = "/tmp/record_bench";
};

int RunSoak(const SoakArgs& a) {
  fs::create_directories(a.dir);
  const std::string domain = std::to_string(rover::testing::FreshDomainId());
  constexpr int kTopics = 4;
  constexpr double kSizeKib = 256.0;
  // factor x B of payload per window, over four topics.
  const double rate_hz = a.factor * a.max_mib * 1024.0 / a.window_s / (kTopics * kSizeKib);
  rover::testing::ProcessOptions recorder_options;
  recorder_options.log_path = a.dir + "/soak_recorder.log";
  auto recorder = Process::Start({ROVER_BRIDGE_BIN, "record", "--domain", domain, "--snapshot-duration",
                                  std::to_string(a.window_s), "--snapshot-after", "0", "--snapshot-max-bytes",
                                  std::to_string(static_cast<long long>(a.max_mib * kMiB)), "--snapshot-on",
                                  "none", "--snapshot-dir", a.dir, "--progress-interval", "60"},
                                 recorder_options);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const double idle_mib = recorder ? rover::testing::ResidentMiB(recorder->pid()) : 0.0;
  rover::testing::ProcessOptions publisher_options;
  publisher_options.log_path = a.dir + "/soak_publisher.log";
  auto publisher = Process::Start(
      {ROVER_BLOB_PUBLISHER, "--domain", domain, "--topics", std::to_string(kTopics), "--size-kib",
       std::to_string(kSizeKib), "--rate", std::to_string(rate_hz), "--seconds", std::to_string(a.seconds)},
      publisher_options);
  if (!recorder || !publisher) return 1;
  std::printf(
      "soak: B = %.0f MiB, window %.0f s, %.1f MiB/s offered (%.1fx B per window) for %.0f s; idle RSS %.1f "
      "MiB\n",
      a.max_mib, a.window_s, rate_hz * kTopics * kSizeKib / 1024.0, a.factor, a.seconds, idle_mib);
  double max_mib = 0.0;
  const auto t0 = Clock::now();
  int next_snapshot_s = 60;
  while (publisher->Running() && recorder->Running()) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    max_mib = std::max(max_mib, rover::testing::ResidentMiB(recorder->pid()));
    const double t = Since(t0);
    if (t >= next_snapshot_s) {
      recorder->Signal(SIGUSR1);
      std::printf("[%5.0f s] RSS %.1f MiB (max %.1f)\n", t, rover::testing::ResidentMiB(recorder->pid()),
                  max_mib);
      std::fflush(stdout);
      next_snapshot_s += 60;
    }
  }
  const double final_mib = rover::testing::ResidentMiB(recorder->pid());
  recorder->Signal(SIGINT);
  (void)recorder->Wait(std::chrono::seconds(60));
  int snapshots = 0;
  for (const auto& e : fs::directory_iterator(a.dir)) {
    if (e.path().extension() == ".mcap") {
      ++snapshots;
      fs::remove(e.path());
    }
  }
  const double limit = a.max_mib + 32.0;
  std::printf("soak: max RSS %.1f MiB, final %.1f MiB, limit B + 32 = %.0f MiB: %s; %d snapshots written\n",
              max_mib, final_mib, limit, max_mib <= limit ? "within" : "EXCEEDED", snapshots);
  return max_mib <= limit ? 0 : 1;
}

std::vector<double> ParseRates(const std::string& list) {
  std::vector<double> out;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(std::stod(item));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rover-bridge record: throughput with camera-sized messages, and the snapshot memory's soak"};
  app.require_subcommand(1);
  ThroughputArgs t;
  std::string rates = "30";
  auto* throughput = app.add_subcommand("throughput", "MB/s, drops and CPU against the disk's write floor");
  throughput->add_option("--topics", t.topics)->check(CLI::Range(1, 16));
  throughput->add_option("--size-kib", t.size_kib)->check(CLI::Range(1.0, 16384.0));
  throughput->add_option("--rates", rates, "per-topic rates [Hz], comma-separated, ascending");
  throughput->add_option("--seconds", t.seconds)->check(CLI::Range(1.0, 3600.0));
  throughput->add_option("--compression", t.compression)->check(CLI::IsMember({"none", "zstd", "lz4"}));
  throughput->add_option("--dir", t.dir, "where the files go (the disk measured)");
  SoakArgs s;
  auto* soak = app.add_subcommand("soak", "the snapshot memory's resident size under twice its bound");
  soak->add_option("--seconds", s.seconds)->check(CLI::Range(5.0, 86400.0));
  soak->add_option("--max-mib", s.max_mib, "the memory bound B [MiB]")->check(CLI::Range(1.0, 65536.0));
  soak->add_option("--window-s", s.window_s, "--snapshot-duration [s]")->check(CLI::Range(1.0, 3600.0));
  soak->add_option("--factor", s.factor, "traffic per window, in B")->check(CLI::Range(0.1, 100.0));
  soak->add_option("--dir", s.dir);
  CLI11_PARSE(app, argc, argv);
  if (*throughput) {
    t.rates = ParseRates(rates);
    return RunThroughput(t);
  }
  return RunSoak(s);
}
