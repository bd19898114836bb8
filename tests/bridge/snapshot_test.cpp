// rover-bridge record in snapshot mode, as separate processes on a fresh domain with the
// test publisher (reliable, KEEP_ALL: DDS loses nothing, so any gap is the recorder's):
//  1. SIGUSR1 twice, 0.5 s apart, and one `rover-bridge snapshot` request: one file per
//     incident (the second signal extends the first file), each opening with the latched
//     e-stop at its start, the triggers in its metadata, every state of its span with no
//     seq missing, decoded by @mcap/core and Foxglove's CDR reader.
//  2. A continuous recording (-o) beside snapshot mode: both files, each complete.
//  3. SIGKILL while a snapshot is being written: no file under its final name, only
//     the temporary ".partial", which `recover` rebuilds up to its last flush.
//  4. The memory bound B under twice its traffic (blob_publisher, camera-sized): the
//     recorder's resident size stays within B + 32 MiB, the evictions are counted (the
//     10-minute soak is bench/record_bench soak).
#include <signal.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "bridge_test_support.hpp"
#include "rover/mcap/reader.hpp"
#include "rover/record/loss.hpp"

namespace rover::bridge_test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::vector<fs::path> Files(const fs::path& dir, const std::string& ending) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.size() >= ending.size() &&
        name.compare(name.size() - ending.size(), ending.size(), ending) == 0) {
      out.push_back(e.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

const mcap::Metadata* FindMetadata(const mcap::Reader& reader, const std::string& name) {
  for (const auto& m : reader.metadata()) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

struct SnapshotRun {
  int domain = 0;
  fs::path dir;
  std::unique_ptr<testing::Process> recorder;
  std::unique_ptr<testing::Process> publisher;

  // The recorder in snapshot mode (alone unless the arguments give -o), automatic
  // triggers off, then the publisher: `count` states at 50 Hz after a latched e-stop.
  bool Start(const std::vector<std::string>& snapshot_args, int count) {
    domain = testing::FreshDomainId();
    dir = TempPath("snapshots");
    fs::create_directories(dir);
    std::vector<std::string> argv = {
        ROVER_BRIDGE_EXE, "record",        "--domain", std::to_string(domain), "--snapshot-dir",
        dir.string(),     "--snapshot-on", "none",     "--progress-interval",  "1"};
    argv.insert(argv.end(), snapshot_args.begin(), snapshot_args.end());
    testing::ProcessOptions recorder_options;
    recorder_options.log_path = TempPath("recorder.log");
    recorder = testing::Process::Start(argv, recorder_options);
    testing::ProcessOptions publisher_options;
    publisher_options.log_path = TempPath("publisher.log");
    publisher = testing::Process::Start(
        {ROVER_BRIDGE_PUBLISHER, "--domain", std::to_string(domain), "--count", std::to_string(count),
         "--rate", "50", "--reliable", "--keep-all", "--estop"},
        publisher_options);
    if (!recorder || !publisher) return false;
    // States flowing: the recorder has subscribed ("matched" comes once it did).
    return testing::WaitUntil([&] { return publisher->LogTail().find("matched") != std::string::npos; }, 20s);
  }
};

TEST(BridgeSnapshot, SignalsAndARequestEachWriteOneCompleteFileAndTwoTriggersHalfASecondApartLoseNothing) {
  SnapshotRun run;
  ASSERT_TRUE(run.Start({"--snapshot-duration", "1.5", "--snapshot-after", "0.3"}, /*count=*/450))
      << "no match";
  std::this_thread::sleep_for(2500ms);  // more than the 1.5 s of memory
  run.recorder->Signal(SIGUSR1);
  std::this_thread::sleep_for(500ms);
  run.recorder->Signal(SIGUSR1);
  std::this_thread::sleep_for(2500ms);
  const RunResult request = RunCommand(
      {ROVER_BRIDGE_EXE, "snapshot", "--domain", std::to_string(run.domain), "--reason", "from the test"},
      30s);
  ASSERT_EQ(request.exit_code, 0) << request.log;
  ASSERT_TRUE(run.publisher->Wait(60s).has_value()) << run.publisher->LogTail();
  run.recorder->Signal(SIGINT);
  ASSERT_EQ(run.recorder->Wait(20s), 0) << run.recorder->LogTail();

  EXPECT_TRUE(Files(run.dir, ".partial").empty());
  const auto signal_files = Files(run.dir, "_signal.mcap");
  const auto request_files = Files(run.dir, "_request.mcap");
  ASSERT_EQ(signal_files.size(), 1u) << run.recorder->LogTail();
  ASSERT_EQ(request_files.size(), 1u) << run.recorder->LogTail();

  for (const fs::path& file : {signal_files[0], request_files[0]}) {
    SCOPED_TRACE(file.string());
    mcap::Reader reader;
    ASSERT_TRUE(reader.Open(file.string()).ok());
    EXPECT_TRUE(reader.complete() && reader.warnings().empty());
    const mcap::Metadata* snapshot = FindMetadata(reader, "roverlink.snapshot");
    ASSERT_NE(snapshot, nullptr);
    const std::uint64_t start = std::stoull(snapshot->metadata.at("start_ns"));
    const std::uint64_t end = std::stoull(snapshot->metadata.at("end_ns"));
    const std::uint64_t first_trigger = std::stoull(snapshot->metadata.at("trigger_0_time_ns"));
    EXPECT_EQ(start, first_trigger - 1'500'000'000u);
    const bool is_signal = file == signal_files[0];
    if (is_signal) {
      // The second signal came 0.5 s later, inside the first one's span: one file for both.
      ASSERT_EQ(snapshot->metadata.at("triggers"), "2");
      const std::uint64_t second = std::stoull(snapshot->metadata.at("trigger_1_time_ns"));
      EXPECT_NEAR(static_cast<double>(second - first_trigger) * 1e-9, 0.5, 0.25);
      EXPECT_EQ(end, second + 300'000'000u);
      EXPECT_EQ(snapshot->metadata.at("trigger_1_reason"), "SIGUSR1");
    } else {
      EXPECT_EQ(snapshot->metadata.at("triggers"), "1");
      EXPECT_EQ(end, first_trigger + 300'000'000u);
      EXPECT_NE(snapshot->metadata.at("trigger_0_reason").find("from the test"), std::string::npos);
    }
    // First the latched e-stop, stamped with the start; then every state of the span.
    std::vector<std::pair<std::string, std::uint64_t>> order;
    ASSERT_TRUE(reader
                    .ReadMessages({},
                                  [&](const mcap::MessageView& m) {
                                    order.emplace_back(m.channel.topic, m.message.log_time);
                                    return true;
                                  })
                    .ok());
    ASSERT_FALSE(order.empty());
    EXPECT_EQ(order.front().first, "rt/rover/estop");
    EXPECT_EQ(order.front().second, start);
    const auto states = ReadStates(file.string());
    ASSERT_GE(states.size(), 2u);
    const double span_s = static_cast<double>(end - start) * 1e-9;
    EXPECT_GE(static_cast<double>(states.size()), span_s * 50.0 * 0.9) << span_s << " s";
    for (std::size_t i = 1; i < states.size(); ++i) {
      ASSERT_EQ(states[i].state.seq(), states[i - 1].state.seq() + 1) << "a state of the span is missing";
    }
    EXPECT_GE(states.front().log_time, start);
    EXPECT_LE(states.back().log_time, end);
    // The first and last state lie within one state period (20 ms) of the span's ends
    // (plus scheduling: 5 ms, 45 ms under AddressSanitizer).
#if defined(__SANITIZE_ADDRESS__)
    constexpr std::uint64_t kSlackNs = 45'000'000;
#else
    constexpr std::uint64_t kSlackNs = 5'000'000;
#endif
    EXPECT_LE(states.front().log_time - start, 20'000'000u + kSlackNs);
    EXPECT_LE(end - states.back().log_time, 20'000'000u + kSlackNs);
    const mcap::Metadata* loss = FindMetadata(reader, std::string(record::kLossMetadataName));
    ASSERT_NE(loss, nullptr);
    EXPECT_EQ(record::ParseLossMetadata(*loss).at("rt/rover/state").Total(), 0u);
    if (HaveNodeReader()) {
      nlohmann::json json;
      ASSERT_NO_FATAL_FAILURE(ReadWithNode(file.string(), 0, &json));
      EXPECT_TRUE(json["summaryMatches"].get<bool>()) << json.dump();
      EXPECT_EQ(json["messagesRead"].get<std::size_t>(), order.size()) << json.dump();
      EXPECT_EQ(json["topics"]["rt/rover/state"]["decoded"].get<std::size_t>(), states.size()) << json.dump();
    }
  }
}

TEST(BridgeSnapshot, AContinuousRecordingAndSnapshotsRunTogetherFromTheSameReaders) {
  SnapshotRun run;
  const std::string continuous = TempPath("continuous.mcap");
  ASSERT_TRUE(
      run.Start({"-o", continuous, "--snapshot-duration", "1", "--snapshot-after", "0.2"}, /*count=*/150))
      << "no match";
  std::this_thread::sleep_for(1500ms);
  run.recorder->Signal(SIGUSR1);
  ASSERT_TRUE(run.publisher->Wait(60s).has_value()) << run.publisher->LogTail();
  run.recorder->Signal(SIGINT);
  ASSERT_EQ(run.recorder->Wait(20s), 0) << run.recorder->LogTail();
  // Every state in the continuous file, a second and a fifth of them in the snapshot.
  const auto all = ReadStates(continuous);
  EXPECT_EQ(all.size(), 150u) << run.recorder->LogTail();
  const auto snapshots = Files(run.dir, "_signal.mcap");
  ASSERT_EQ(snapshots.size(), 1u) << run.recorder->LogTail();
  const auto some = ReadStates(snapshots[0].string());
  EXPECT_GE(some.size(), 50u);
  EXPECT_LE(some.size(), 65u);
  for (const std::string& file : {continuous, snapshots[0].string()}) {
    mcap::Reader reader;
    ASSERT_TRUE(reader.Open(file).ok()) << file;
    const mcap::Metadata* loss = FindMetadata(reader, std::string(record::kLossMetadataName));
    ASSERT_NE(loss, nullptr) << file;
    EXPECT_EQ(record::ParseLossMetadata(*loss).at("rt/rover/state").Total(), 0u) << file;
  }
}

TEST(BridgeSnapshot, AProcessKilledWhileWritingLeavesNoFileUnderTheFinalName) {
  SnapshotRun run;
  ASSERT_TRUE(run.Start({"--snapshot-duration", "1", "--snapshot-after", "30"}, /*count=*/2000))
      << "no match";
  std::this_thread::sleep_for(1500ms);
  run.recorder->Signal(SIGUSR1);
  // Killed once the snapshot's first flush (every 1 s, --flush-interval) is on disk whole:
  // a file with bytes in it may be caught in the middle of that write, so a copy of it is
  // recovered until the second before the trigger comes back.
  const std::string probe = TempPath("probe.mcap.partial");
  const std::string probe_recovered = TempPath("probe-recovered.mcap");
  ASSERT_TRUE(testing::WaitUntil(
      [&] {
        const auto partial = Files(run.dir, ".partial");
        if (partial.empty()) return false;
        std::error_code copy_error;
        fs::copy_file(partial.front(), probe, fs::copy_options::overwrite_existing, copy_error);
        if (copy_error) return false;
        const RunResult r = RunCommand({ROVER_BRIDGE_EXE, "recover", probe, "-o", probe_recovered}, 30s);
        return r.exit_code == 0 && ReadStates(probe_recovered).size() >= 40u;
      },
      20s))
      << run.recorder->LogTail();
  run.recorder->Signal(SIGKILL);
  (void)run.recorder->Wait(10s);
  run.publisher->Stop();
  EXPECT_TRUE(Files(run.dir, ".mcap").empty());
  const auto partial = Files(run.dir, ".mcap.partial");
  ASSERT_EQ(partial.size(), 1u);
  // What was flushed comes back: the incident survives the crash.
  const std::string recovered = TempPath("recovered.mcap");
  const RunResult recover =
      RunCommand({ROVER_BRIDGE_EXE, "recover", partial[0].string(), "-o", recovered}, 60s);
  ASSERT_EQ(recover.exit_code, 0) << recover.log;
  EXPECT_GE(ReadStates(recovered).size(), 40u) << recover.log;  // at least the second before the trigger
}

TEST(BridgeSnapshot, TheMemoryStaysWithinItsBoundUnderTwiceItsTraffic) {
#if defined(__SANITIZE_ADDRESS__)
  // ASan's shadow memory and its quarantine of freed blocks (256 MiB) are resident too.
  GTEST_SKIP() << "resident size is not the program's under AddressSanitizer";
#endif
  constexpr double kBoundMiB = 16.0;
  const int domain = testing::FreshDomainId();
  const fs::path dir = TempPath("soak");
  fs::create_directories(dir);
  testing::ProcessOptions recorder_options;
  recorder_options.log_path = TempPath("soak-recorder.log");
  auto recorder =
      testing::Process::Start({ROVER_BRIDGE_EXE, "record", "--domain", std::to_string(domain),
                               "--snapshot-duration", "2", "--snapshot-max-bytes", "16MiB", "--snapshot-on",
                               "none", "--snapshot-dir", dir.string(), "--progress-interval", "1"},
                              recorder_options);
  // 4 topics x 256 KiB x 16 Hz = 16 MiB/s: two bounds per 2 s window.
  testing::ProcessOptions publisher_options;
  publisher_options.log_path = TempPath("soak-publisher.log");
  auto publisher =
      testing::Process::Start({ROVER_BLOB_PUBLISHER, "--domain", std::to_string(domain), "--topics", "4",
                               "--size-kib", "256", "--rate", "16", "--seconds", "15"},
                              publisher_options);
  ASSERT_TRUE(recorder && publisher);
  double max_mib = 0.0;
  while (publisher->Running()) {
    std::this_thread::sleep_for(250ms);
    max_mib = std::max(max_mib, testing::ResidentMiB(recorder->pid()));
  }
  recorder->Signal(SIGINT);
  ASSERT_EQ(recorder->Wait(20s), 0) << recorder->LogTail();
  const std::string log = recorder->LogTail(100000);
  std::printf("soak (15 s): max RSS %.1f MiB against a bound of %.0f MiB + 32\n", max_mib, kBoundMiB);
  EXPECT_GT(max_mib, kBoundMiB * 0.5) << "the memory never filled: no traffic?\n" << log;
  EXPECT_LE(max_mib, kBoundMiB + 32.0) << log;
  // Twice the bound per window: the oldest messages went, counted per topic in the
  // summary ("LOST dds 0, queue 0, snapshot memory 123, seq gaps 0").
  std::uint64_t evicted = 0;
  const std::regex counted("snapshot memory ([0-9]+)");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), counted); it != std::sregex_iterator(); ++it) {
    evicted += std::stoull((*it)[1].str());
  }
  EXPECT_GT(evicted, 0u) << log;
}

}  // namespace
}  // namespace rover::bridge_test
