#include "record.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "rover/common/clock.hpp"
#include "rover/common/exit_code.hpp"
#include "rover/common/log.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/idl/topics.hpp"
#include "rover/record/recorder.hpp"
#include "rover/record/ros2_profile.hpp"
#include "rover_msgsPubSubTypes.h"
#include "run_support.hpp"

namespace rover::bridge_app {
namespace {

double Mb(std::uint64_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0); }

std::string DefaultOutputName() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char name[64];
  std::strftime(name, sizeof(name), "rover_%Y%m%d_%H%M%S.mcap", &local);
  return name;
}

std::string DirectoryOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash == 0 ? 1 : slash);
}

record::RecorderOptions ToRecorderOptions(const RecordArgs& args) {
  record::RecorderOptions options;
  const bool snapshots = args.snapshot_duration_s > 0.0;
  // In snapshot mode a continuous recording runs only when asked for with -o.
  options.write_file = !snapshots || !args.output.empty();
  options.output_path = args.output.empty() ? DefaultOutputName() : args.output;
  options.filter = args.selection.Filter();
  options.compression = mcap::CompressionFromName(args.compression).value_or(mcap::Compression::kZstd);
  options.flush_interval_s = args.flush_interval_s;
  options.split_size_bytes = static_cast<std::uint64_t>(args.split_size_mb * 1024.0 * 1024.0);
  options.split_duration_s = args.split_duration_s;
  options.chunk_size_bytes = static_cast<std::uint64_t>(args.chunk_size_kb * 1024.0);
  options.profile = args.profile == "ros2" ? std::string(record::kRos2Profile) : std::string();
  if (snapshots) {
    record::SnapshotOptions& s = options.snapshot;
    s.duration_s = args.snapshot_duration_s;
    s.after_s = args.snapshot_after_s;
    s.max_bytes = args.snapshot_max_bytes;
    s.directory = !args.snapshot_dir.empty() ? args.snapshot_dir
                  : !args.output.empty()     ? DirectoryOf(args.output)
                                             : std::string(".");
    s.prefix = args.snapshot_prefix;
    // Checked when parsed (--snapshot-on's validator).
    const auto triggers = record::ParseAutoTriggers(args.snapshot_on);
    if (triggers.ok()) s.triggers = *triggers;
  }
  return options;
}

void PrintProgress(const record::Recorder& recorder, double elapsed_s, bool snapshots) {
  const auto s = recorder.Stats();
  std::fprintf(stderr, "[%7.1f s] %llu received  %llu msgs  %.2f MB  %zu topics  %llu lost", elapsed_s,
               static_cast<unsigned long long>(s.received), static_cast<unsigned long long>(s.written),
               Mb(s.file_bytes), s.topics, static_cast<unsigned long long>(s.lost));
  if (snapshots) {
    std::fprintf(stderr, "  %zu snapshots  %llu dropped from memory", s.snapshots.size(),
                 static_cast<unsigned long long>(s.snapshot_dropped));
  }
  std::fprintf(stderr, "\n");
}

void PrintSummary(const record::Recorder& recorder, double elapsed_s, double cpu_s) {
  const auto s = recorder.Stats();
  std::fprintf(stderr, "\nrecording summary\n");
  for (const auto& file : s.files) std::fprintf(stderr, "  file: %s\n", file.c_str());
  for (const auto& file : s.snapshots) std::fprintf(stderr, "  snapshot: %s\n", file.c_str());
  for (const auto& t : recorder.Topics()) {
    std::string lost;
    if (t.loss.Total() > 0) {
      lost = "  LOST dds " + std::to_string(t.loss.dds_lost) + ", queue " +
             std::to_string(t.loss.queue_dropped) + ", snapshot memory " +
             std::to_string(t.loss.snapshot_dropped) + ", seq gaps " + std::to_string(t.loss.seq_gaps);
    }
    std::fprintf(stderr, "  %-32s %-36s %8llu received %8llu msgs  %9.3f MB  %s/%s%s%s\n", t.topic.c_str(),
                 t.type_name.c_str(), static_cast<unsigned long long>(t.received),
                 static_cast<unsigned long long>(t.messages), Mb(t.bytes), t.reliability.c_str(),
                 t.durability.c_str(), t.has_schema ? "" : "  (no schema)", lost.c_str());
  }
  std::fprintf(stderr,
               "  recorded %llu messages (%.3f MB payload, %.3f MB on disk) on %zu topics in %.2f s; "
               "received %llu, lost %llu; queue high water %llu; %zu snapshots; cpu %.2f s (%.1f%%)\n",
               static_cast<unsigned long long>(s.written), Mb(s.payload_bytes), Mb(s.file_bytes), s.topics,
               elapsed_s, static_cast<unsigned long long>(s.received),
               static_cast<unsigned long long>(s.lost), static_cast<unsigned long long>(s.queue_high_water),
               s.snapshots.size(), cpu_s, elapsed_s > 0.0 ? 100.0 * cpu_s / elapsed_s : 0.0);
}

void PrintStart(const RecordArgs& args, const record::RecorderOptions& options, int domain) {
  if (options.write_file) {
    std::fprintf(stderr, "recording domain %d to %s (%s, flush every %.2f s)\n", domain,
                 options.output_path.c_str(), args.compression.c_str(), options.flush_interval_s);
  }
  if (options.snapshot.duration_s > 0.0) {
    std::fprintf(stderr,
                 "snapshot mode on domain %d: the last %.1f s and %.1f s after each trigger (%s; SIGUSR1; "
                 "rover-bridge snapshot) into %s/%s_*.mcap, memory bound %.0f MB\n",
                 domain, options.snapshot.duration_s, options.snapshot.after_s, args.snapshot_on.c_str(),
                 options.snapshot.directory.c_str(), options.snapshot.prefix.c_str(),
                 Mb(options.snapshot.max_bytes));
  }
  std::fprintf(stderr, "Ctrl-C to stop\n");
}

}  // namespace

int RunRecord(const RecordArgs& args, const std::atomic<bool>& stop, std::atomic<int>& snapshot_signals) {
  const record::RecorderOptions options = ToRecorderOptions(args);
  const bool snapshots = options.snapshot.duration_s > 0.0;
  std::unique_ptr<LiveSession> live;
  record::RecorderOptions with_live = options;
  if (args.live) {
    auto started = LiveSession::Start(args.live_args, args.selection.dds);
    if (!started.ok()) return FailBeforeRun("rover-bridge record --live", started.status());
    live = std::move(started).value();
    with_live.observer = live->observer();
    std::fprintf(stderr, "serving live on %s\n", live->ConnectUrl().c_str());
  }
  auto created_participant = MakeParticipant(args.selection.dds, "rover-bridge-record", /*every_topic=*/true);
  if (!created_participant.ok()) return FailBeforeRun("rover-bridge", created_participant.status());
  const std::unique_ptr<dds::Participant> participant = std::move(created_participant).value();
  const dds::CredentialsWatch credentials(participant->credentials());
  auto granted = GrantedTopics(args.selection.dds);
  if (!granted.ok()) return FailBeforeRun("rover-bridge record", granted.status());
  with_live.may_subscribe = granted->may_subscribe;
  auto created = record::Recorder::Create(*participant, with_live);
  if (!created.ok()) return FailBeforeRun("rover-bridge record", created.status());
  const std::unique_ptr<record::Recorder> recorder = std::move(created).value();
  PrintStart(args, options, participant->domain_id());

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const double cpu_start = ProcessCpuSeconds();
  const auto progress_period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(args.progress_interval_s));
  auto next_progress = start + progress_period;
  int signals_seen = 0;
  while (!stop.load() && !recorder->Failed()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (live) live->Tick();
    for (const int signals = snapshot_signals.load(); signals_seen < signals; ++signals_seen) {
      if (snapshots) {
        recorder->TriggerSnapshot("SIGUSR1");
      } else {
        ROVER_LOG_WARN("SIGUSR1 ignored: not in snapshot mode (--snapshot-duration)");
      }
    }
    const auto now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - start).count();
    if (args.duration_s > 0.0 && elapsed >= args.duration_s) break;
    if (args.progress_interval_s > 0.0 && now >= next_progress) {
      PrintProgress(*recorder, elapsed, snapshots);
      if (live) std::fprintf(stderr, "          %s\n", live->ProgressLine().c_str());
      next_progress += progress_period;
    }
  }
  const mcap::Status status = recorder->Stop();
  if (live) live->Stop();
  PrintSummary(*recorder, std::chrono::duration<double>(Clock::now() - start).count(),
               ProcessCpuSeconds() - cpu_start);
  if (!status.ok()) {
    // The recording ran: a write error is a runtime failure (1) whatever the writer's
    // code, which the message keeps.
    std::fprintf(stderr, "rover-bridge record: %s\n", status.ToString().c_str());
    return cli::kExitRuntime;
  }
  if (!participant->discovery_server_answered()) {
    // A recorder that never reached a server discovered nothing: the run failed, even
    // if the file is a valid, empty recording.
    std::fprintf(stderr, "rover-bridge record: no discovery server answered during the run (%s)\n",
                 participant->discovery_servers().c_str());
    return cli::kExitRuntime;
  }
  return ExitAfterRun(credentials, cli::kExitOk);
}

int RunSnapshotRequest(const SnapshotRequestArgs& args) {
  auto created = MakeParticipant(args.dds, "rover-bridge-snapshot");
  if (!created.ok()) return FailBeforeRun("rover-bridge snapshot", created.status());
  const std::unique_ptr<dds::Participant> participant = std::move(created).value();
  auto writer =
      dds::Writer<rover::msg::SnapshotRequestPubSubType>::Create(*participant, topics::kSnapshotRequest);
  if (!writer.ok()) return FailBeforeRun("rover-bridge snapshot", writer.status());
  const auto timeout = std::chrono::milliseconds(static_cast<std::int64_t>(args.timeout_s * 1000.0));
  if (!(*writer)->WaitForReaders(1, timeout)) {
    std::fprintf(stderr, "rover-bridge snapshot: no recorder on domain %d subscribed within %.1f s\n",
                 participant->domain_id(), args.timeout_s);
    return cli::kExitRuntime;
  }
  rover::msg::SnapshotRequest request;
  request.stamp_ns(SystemClock::Instance().WallNs());
  request.seq(1);
  std::string requester = args.requester;
  if (requester.empty()) {
    char host[256] = {};
    (void)gethostname(host, sizeof(host) - 1);
    const char* user = std::getenv("USER");
    requester = std::string(user != nullptr ? user : "user") + "@" + host;
  }
  request.requester_id(requester);
  request.reason(args.reason);
  if (!(*writer)->Write(request) || !(*writer)->WaitForAcknowledgments(timeout)) {
    std::fprintf(stderr, "rover-bridge snapshot: the request was not acknowledged within %.1f s\n",
                 args.timeout_s);
    return cli::kExitRuntime;
  }
  std::fprintf(stderr, "snapshot requested from %d recorder(s) on domain %d: %s\n",
               (*writer)->MatchedReaders(), participant->domain_id(), args.reason.c_str());
  return cli::kExitOk;
}

namespace {

// Snapshot mode's options, each of which needs --snapshot-duration; with snapshot mode
// on and no -o there is no continuous file, so its split options are refused.
void AddSnapshotOptions(CLI::App* record, RecordArgs* a, const std::vector<CLI::Option*>& continuous) {
  const std::string group = "Snapshot mode (a black box: the last seconds before each incident)";
  CLI::Option* duration =
      record
          ->add_option(
              "--snapshot-duration", a->snapshot_duration_s,
              "[s] keep this much of every topic in memory and write it on a trigger (snapshot mode)")
          ->check(CLI::Range(0.1, 86400.0))
          ->group(group);
  const std::vector<CLI::Option*> options = {
      record
          ->add_option("--snapshot-after", a->snapshot_after_s,
                       "[s] keep recording into a snapshot after its trigger")
          ->check(CLI::Range(0.0, 3600.0)),
      record
          ->add_option("--snapshot-max-bytes", a->snapshot_max_bytes,
                       "memory bound (e.g. 256MiB, 1G); the oldest messages go first, counted")
          ->transform(CLI::AsSizeValue(false)),
      record->add_option("--snapshot-dir", a->snapshot_dir,
                         "where snapshots go (default: the directory of -o, or .)"),
      record->add_option("--snapshot-prefix", a->snapshot_prefix,
                         "snapshot file names: <prefix>_<time>_<kind>.mcap"),
      record
          ->add_option(
              "--snapshot-on", a->snapshot_on,
              "automatic triggers: estop, stop (a vehicle leaving DRIVING for a timeout, an e-stop or a "
              "fault), diagnostics (a ROS 2 status turning ERROR), comma-separated, or none")
          ->check([](const std::string& list) {
            const auto parsed = record::ParseAutoTriggers(list);
            return parsed.ok() ? std::string() : parsed.status().message();
          })};
  for (CLI::Option* option : options) option->group(group)->needs(duration);
  CLI::Option* output = continuous.front();
  record->final_callback([a, output, continuous] {
    if (a->snapshot_duration_s <= 0.0 || output->count() > 0) return;
    for (CLI::Option* option : continuous) {
      if (option != output && option->count() > 0) {
        throw CLI::ValidationError(
            option->get_name(), "applies to the continuous recording: with --snapshot-duration, give -o too");
      }
    }
  });
}

}  // namespace

CLI::App* AddRecordCommand(CLI::App& app, RecordArgs* a) {
  auto* record = app.add_subcommand(
      "record",
      "record DDS topics into MCAP (raw CDR, omgidl schemas): continuously, in snapshot mode, or both");
  record->footer(
      "Modes:\n"
      "  continuous     every sample into -o (default rover_<date>_<time>.mcap), optionally split\n"
      "  snapshot mode  --snapshot-duration S: the last S seconds in memory (--snapshot-max-bytes),\n"
      "                 written to <dir>/<prefix>_<time>_<kind>.mcap on a trigger: an e-stop, a vehicle\n"
      "                 leaving DRIVING, a diagnostics error (--snapshot-on), SIGUSR1, or\n"
      "                 `rover-bridge snapshot`; without -o no continuous file is written\n"
      "Every file ends with a roverlink.loss record (what DDS, the queue or the memory lost).\n"
      "See docs/MCAP.md.");
  AddTopicSelection(record, &a->selection, "record");
  CLI::Option* output = record->add_option(
      "-o,--output", a->output,
      "output file (default rover_<date>_<time>.mcap; in snapshot mode, none unless given)");
  record->add_option("--compression", a->compression, "chunk compression")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}));
  record
      ->add_option(
          "--flush-interval", a->flush_interval_s,
          "[s] flush the open files (a snapshot's too) at least this often: bounds the loss on a crash")
      ->check(CLI::Range(0.01, 3600.0));
  CLI::Option* split_size =
      record->add_option("--split-size", a->split_size_mb, "[MB] start a new numbered file at this size")
          ->check(CLI::NonNegativeNumber);
  CLI::Option* split_duration = record
                                    ->add_option("--split-duration", a->split_duration_s,
                                                 "[s] start a new numbered file after this span")
                                    ->check(CLI::NonNegativeNumber);
  record->add_option("--duration", a->duration_s, "[s] stop by itself after this long (0 = until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  record->add_option("--progress-interval", a->progress_interval_s, "[s] progress lines (0 = none)")
      ->check(CLI::NonNegativeNumber);
  record->add_option("--chunk-size", a->chunk_size_kb, "[KiB] uncompressed chunk size")
      ->check(CLI::Range(1.0, 1048576.0));
  record
      ->add_option("--profile", a->profile,
                   "dds: DDS names, omgidl schemas; ros2: as rosbag2 writes (ROS names, ros2idl, "
                   "offered_qos_profiles)")
      ->check(CLI::IsMember({"dds", "ros2"}));
  CLI::Option* live = record->add_flag(
      "--live", a->live, "also serve the topics to Foxglove over WebSocket (see `live --help`)");
  AddLiveOptions(record, &a->live_args, live);
  AddSnapshotOptions(record, a, {output, split_size, split_duration});
  return record;
}

CLI::App* AddSnapshotCommand(CLI::App& app, SnapshotRequestArgs* a) {
  auto* snapshot = app.add_subcommand(
      "snapshot", "ask every recorder in snapshot mode to write a snapshot now (rt/rover/bridge/snapshot)");
  dds::AddDdsOptions(*snapshot, &a->dds);
  snapshot->add_option("--reason", a->reason, "why (in the snapshot's metadata)");
  snapshot->add_option("--requester", a->requester, "who asks (default user@host)");
  snapshot->add_option("--timeout", a->timeout_s, "[s] wait this long for a recorder")
      ->check(CLI::Range(0.1, 3600.0));
  return snapshot;
}

}  // namespace rover::bridge_app
