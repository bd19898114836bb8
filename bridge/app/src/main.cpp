// rover-bridge: record DDS traffic to MCAP, play it back, inspect, repair, cut, filter
// and merge files.
//
//   rover-bridge record [-o out.mcap] [--topic PATTERN]... [--exclude PATTERN]...
//                       [--snapshot-duration S [--snapshot-after S2] ...]   (record.hpp)
//   rover-bridge snapshot [--reason TEXT]    (ask the recorders in snapshot mode)
//   rover-bridge play <file.mcap> [--rate F] [--start-offset S] [--loop] [--topic P]...
//   rover-bridge info <file.mcap> [--json]
//   rover-bridge recover <in.mcap> [-o out.mcap]
//   rover-bridge live [--port N] [--allow-publish TOPIC]... [--topic P]... (Foxglove WebSocket)
//   rover-bridge cut <in.mcap> -o out.mcap [--from S] [--to S]
//   rover-bridge filter <in.mcap> -o out.mcap [--topic P]... [--regex R]... [--exclude P]...
//   rover-bridge merge <a.mcap> <b.mcap>... -o out.mcap
//   (cut, filter and merge take each other's options too: file_tools.hpp)
//
// Exit codes (rover::cli::ExitCodeFor, docs/ERRORS.md): 0 ok, 1 runtime error
// (unreadable/corrupt file, DDS failure, any failure once recording or playback runs),
// 2 usage or configuration (a bad option or DDS setting, a selection no channel matches).
// Logs and progress go to stderr; `info --json` prints JSON on stdout.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <string>
#include <thread>
#include <vector>

#include "rover/common/clock.hpp"
#include "rover/common/cli_config.hpp"
#include "rover/common/log.hpp"
#include "rover/dds/cli.hpp"
#include "rover/dds/participant.hpp"
#include "rover/mcap/info.hpp"
#include "rover/mcap/info_json.hpp"
#include "rover/mcap/reader.hpp"
#include "rover/mcap/recover.hpp"
#include "rover/record/ros2_profile.hpp"
#include "rover/play/player.hpp"
#include "rover/record/recorder.hpp"
#include "file_tools.hpp"
#include "live.hpp"
#include "record.hpp"
#include "run_support.hpp"
#include "topic_selection.hpp"

namespace {

using rover::cli::kExitOk;
using rover::cli::kExitRuntime;
using rover::cli::kExitUsage;

std::atomic<bool> g_stop{false};
std::atomic<int> g_snapshot_signals{0};  // SIGUSR1s: a snapshot each (record)
static_assert(std::atomic<int>::is_always_lock_free, "touched from a signal handler");

extern "C" void OnSignal(int signal) {
  if (signal == SIGUSR1) {
    g_snapshot_signals.fetch_add(1);
  } else {
    g_stop.store(true);
  }
}

void InstallSignalHandlers() {
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  // A recorder must not die of a SIGUSR1 sent outside snapshot mode: it is counted.
  sigaction(SIGUSR1, &action, nullptr);
}

// The DDS options every roverlink process shares (--domain, --network, --interface,
// --peer, --no-shm, --dds-profile: rover/dds/cli.hpp) and the topic patterns, for
// record, play and live alike (topic_selection.hpp).
using DdsOptions = rover::dds::DdsCliOptions;
using rover::bridge_app::TopicSelection;

using rover::bridge_app::MakeParticipant;

using rover::bridge_app::FailBeforeRun;

// --- play -----------------------------------------------------------------------------
// The flags fill the player's own options; only the topic patterns need a step (the
// filter is built from both lists once they are parsed).
struct PlayArgs {
  TopicSelection selection;
  rover::play::PlayerOptions player;
};

int RunPlay(const PlayArgs& args) {
  rover::play::PlayerOptions options = args.player;
  options.filter = args.selection.Filter();
  {
    // Check the file before DDS starts: a bad path fails fast and clearly.
    rover::mcap::Reader probe;
    const rover::mcap::Status status = probe.Open(options.input_path);
    if (!status.ok()) {
      std::fprintf(stderr, "rover-bridge play: cannot read %s: %s\n", options.input_path.c_str(),
                   status.ToString().c_str());
      return rover::cli::ExitCodeFor(status);
    }
  }
  auto created_participant = MakeParticipant(args.selection.dds, "rover-bridge-play");
  if (!created_participant.ok()) return FailBeforeRun("rover-bridge", created_participant.status());
  const std::unique_ptr<rover::dds::Participant> participant = std::move(created_participant).value();
  const rover::dds::CredentialsWatch credentials(participant->credentials());
  auto granted = rover::bridge_app::GrantedTopics(args.selection.dds);
  if (!granted.ok()) return FailBeforeRun("rover-bridge play", granted.status());
  options.may_publish = granted->may_publish;
  auto created = rover::play::Player::Create(*participant, options);
  if (!created.ok()) return FailBeforeRun("rover-bridge play", created.status());
  const std::unique_ptr<rover::play::Player> player = std::move(created).value();
  std::fprintf(stderr, "playing %s on domain %d: %.2f s at rate %.2f%s\n", options.input_path.c_str(),
               participant->domain_id(), player->duration_s(), options.rate, options.loop ? " (loop)" : "");
  for (const auto& t : player->topics()) {
    std::fprintf(stderr, "  %-32s %-36s %s/%s%s\n", t.topic.c_str(), t.type_name.c_str(),
                 t.reliability.c_str(), t.durability.c_str(),
                 t.keyed ? (t.exact_keys ? "  keyed" : "  keyed (key = payload hash: type unknown)") : "");
  }
  const rover::mcap::Status status = player->Run(g_stop, [](const rover::play::PlayerStats& s) {
    std::fprintf(stderr, "[%7.1f s] %llu published\n", s.elapsed_s,
                 static_cast<unsigned long long>(s.published));
  });
  const auto s = player->stats();
  std::fprintf(stderr, "play summary: %llu messages published in %.2f s, %llu refused, %llu passes%s\n",
               static_cast<unsigned long long>(s.published), s.elapsed_s,
               static_cast<unsigned long long>(s.failed), static_cast<unsigned long long>(s.loops),
               g_stop.load() ? " (interrupted)" : "");
  if (!status.ok()) {
    // Playback ran: a failure now is a runtime failure (1) whatever its code.
    std::fprintf(stderr, "rover-bridge play: %s\n", status.ToString().c_str());
    return kExitRuntime;
  }
  return rover::bridge_app::ExitAfterRun(credentials, kExitOk);
}

// --- info -----------------------------------------------------------------------------
int RunInfo(const std::string& path, bool json) {
  rover::mcap::Reader reader;
  const rover::mcap::Status status = reader.Open(path);
  if (!status.ok()) {
    std::fprintf(stderr, "rover-bridge info: cannot read %s: %s\n", path.c_str(), status.ToString().c_str());
    return rover::cli::ExitCodeFor(status);
  }
  const rover::mcap::FileInfo info = rover::mcap::Describe(reader);
  if (json) {
    std::printf("%s\n", rover::mcap::InfoJson(info).dump(1).c_str());
  } else {
    std::printf("file: %s\n%s", path.c_str(), rover::mcap::FormatInfo(info).c_str());
  }
  if (!info.complete || !reader.warnings().empty()) {
    // Still shown (what could be read), but a damaged file is not "ok" to scripts.
    std::fprintf(stderr, "rover-bridge info: %s is %s; `rover-bridge recover %s` rebuilds it\n", path.c_str(),
                 info.complete ? "damaged" : "incomplete (no summary/footer)", path.c_str());
    for (const auto& w : reader.warnings()) std::fprintf(stderr, "  warning: %s\n", w.c_str());
    return kExitRuntime;
  }
  return kExitOk;
}

// --- recover --------------------------------------------------------------------------
std::string DefaultRecoveredName(const std::string& input) {
  const std::size_t slash = input.find_last_of('/');
  const std::size_t dot = input.find_last_of('.');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return (has_ext ? input.substr(0, dot) : input) + ".recovered.mcap";
}

int RunRecover(const std::string& input, std::string output) {
  if (output.empty()) output = DefaultRecoveredName(input);
  if (output == input) {
    std::fprintf(stderr, "rover-bridge recover: output must differ from the input (%s)\n", input.c_str());
    return kExitUsage;
  }
  const auto report = rover::mcap::Recover(input, output);
  if (!report.ok()) {
    std::fprintf(stderr, "rover-bridge recover: cannot recover %s: %s\n", input.c_str(),
                 report.status().ToString().c_str());
    std::remove(output.c_str());  // never leave a half-written output behind
    return rover::cli::ExitCodeFor(report.status());
  }
  const auto& r = report.value();
  std::fprintf(stderr, "%s\n", rover::mcap::FormatRecoverReport(r).c_str());
  const double span_s = r.last_log_time > r.first_log_time
                            ? static_cast<double>(r.last_log_time - r.first_log_time) * 1e-9
                            : 0.0;
  std::fprintf(stderr,
               "recovered %llu messages (%.3f s of data, up to log time %llu ns) into %s; lost %llu bytes of "
               "torn tail and %llu corrupt chunks%s\n",
               static_cast<unsigned long long>(r.messages_recovered), span_s,
               static_cast<unsigned long long>(r.last_log_time), output.c_str(),
               static_cast<unsigned long long>(r.bytes_lost),
               static_cast<unsigned long long>(r.chunks_corrupt),
               r.input_was_complete ? " (the input was already complete)" : "");
  return kExitOk;
}

// --- the command line ------------------------------------------------------------------
// The option tables of the subcommands: each fills its own arguments.
CLI::App* AddPlayCommand(CLI::App& app, PlayArgs* a) {
  auto* play = app.add_subcommand("play", "publish a recording back with its original timing and QoS");
  rover::bridge_app::AddTopicSelection(play, &a->selection, "play");
  play->add_option("file", a->player.input_path, "MCAP file")->required();
  play->add_option("--rate", a->player.rate, "speed factor (2 = twice as fast)")
      ->check(CLI::Range(0.001, 1000.0));
  play->add_option("--start-offset", a->player.start_offset_s, "[s] skip this much of the start")
      ->check(CLI::NonNegativeNumber);
  play->add_flag("--loop", a->player.loop, "repeat until Ctrl-C");
  CLI::Option* wait = play->add_option("--wait-subscribers", a->player.wait_subscribers,
                                       "wait until every topic has this many subscribers before starting")
                          ->check(CLI::NonNegativeNumber);
  play->add_option("--wait-timeout", a->player.wait_timeout_s, "[s] for --wait-subscribers")
      ->check(CLI::PositiveNumber)
      ->needs(wait);
  play->add_flag("--allow-incomplete", a->player.allow_incomplete,
                 "play an unfinished recording (skipping corrupt chunks) instead of refusing");
  return play;
}

struct LiveCommandArgs {
  TopicSelection selection;
  rover::bridge_app::LiveArgs live;
  double duration_s = 0.0;
  double progress_s = 5.0;
};

CLI::App* AddLiveCommand(CLI::App& app, LiveCommandArgs* a) {
  auto* live =
      app.add_subcommand("live", "serve DDS topics live to Foxglove (WebSocket, foxglove.websocket.v1)");
  rover::bridge_app::AddTopicSelection(live, &a->selection, "serve");
  rover::bridge_app::AddLiveOptions(live, &a->live, /*live_flag=*/nullptr);
  live->add_option("--duration", a->duration_s, "[s] stop by itself after this long (0 = until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  live->add_option("--progress-interval", a->progress_s,
                   "[s] progress lines with per-client drops (0 = none)")
      ->check(CLI::NonNegativeNumber);
  return live;
}

struct FileArgs {
  std::string info_path;
  bool info_json = false;
  std::string recover_in;
  std::string recover_out;
};

CLI::App* AddInfoCommand(CLI::App& app, FileArgs* a) {
  auto* info = app.add_subcommand("info", "topics, types, counts, rates, duration, size, compression");
  info->add_option("file", a->info_path, "MCAP file")->required();
  info->add_flag("--json", a->info_json, "print JSON on stdout");
  return info;
}

CLI::App* AddRecoverCommand(CLI::App& app, FileArgs* a) {
  auto* recover = app.add_subcommand("recover", "rebuild the summary of an unfinished or damaged recording");
  recover->add_option("file", a->recover_in, "input MCAP file")->required();
  recover->add_option("-o,--output", a->recover_out, "output file (default <input>.recovered.mcap)");
  return recover;
}

/// An unknown first word is a usage error naming it (CLI11's own message is vaguer).
bool IsKnownSubcommand(int argc, char** argv) {
  if (argc <= 1 || argv[1][0] == '-') return true;
  const std::string name = argv[1];
  for (const char* known :
       {"record", "snapshot", "play", "info", "recover", "live", "cut", "filter", "merge"}) {
    if (name == known) return true;
  }
  std::fprintf(stderr,
               "rover-bridge: unknown subcommand '%s' (record, snapshot, play, info, recover, live, cut, "
               "filter, merge; "
               "see --help)\n",
               name.c_str());
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rover-bridge: record DDS topics to MCAP (Foxglove-compatible), play them back, inspect, repair, "
      "cut, filter and merge files, serve them live to Foxglove"};
  app.require_subcommand(1);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error|off");
  rover::bridge_app::RecordArgs record_args;
  rover::bridge_app::SnapshotRequestArgs snapshot_args;
  PlayArgs play_args;
  LiveCommandArgs live_args;
  FileArgs file_args;
  const CLI::App* record = rover::bridge_app::AddRecordCommand(app, &record_args);
  const CLI::App* snapshot = rover::bridge_app::AddSnapshotCommand(app, &snapshot_args);
  const CLI::App* play = AddPlayCommand(app, &play_args);
  const CLI::App* live = AddLiveCommand(app, &live_args);
  const CLI::App* info = AddInfoCommand(app, &file_args);
  const CLI::App* recover = AddRecoverCommand(app, &file_args);
  using rover::bridge_app::FileTool;
  std::vector<std::pair<FileTool, rover::bridge_app::FileToolArgs>> tool_args = {
      {FileTool::kCut, {}}, {FileTool::kFilter, {}}, {FileTool::kMerge, {}}};
  std::vector<const CLI::App*> tools;
  for (auto& [tool, args] : tool_args)
    tools.push_back(rover::bridge_app::AddFileToolCommand(app, tool, &args));

  if (!IsKnownSubcommand(argc, argv)) return kExitUsage;
  if (const auto code = rover::cli::ParseFlags(app, argc, argv)) return *code;
  rover::log::Level level = rover::log::Level::kInfo;
  if (const auto code = rover::cli::ParseLogLevel("rover-bridge", log_level, &level)) return *code;
  rover::log::Init("rover-bridge", level);

  if (*record) {
    InstallSignalHandlers();
    return rover::bridge_app::RunRecord(record_args, g_stop, g_snapshot_signals);
  }
  if (*snapshot) return rover::bridge_app::RunSnapshotRequest(snapshot_args);
  if (*play) {
    InstallSignalHandlers();
    return RunPlay(play_args);
  }
  if (*live) {
    InstallSignalHandlers();
    return rover::bridge_app::RunLive(live_args.live, live_args.selection, live_args.duration_s,
                                      live_args.progress_s, g_stop);
  }
  if (*info) return RunInfo(file_args.info_path, file_args.info_json);
  if (*recover) return RunRecover(file_args.recover_in, file_args.recover_out);
  for (std::size_t i = 0; i < tools.size(); ++i) {
    if (*tools[i]) return rover::bridge_app::RunFileTool(tool_args[i].first, tool_args[i].second, *tools[i]);
  }
  return kExitUsage;
}
