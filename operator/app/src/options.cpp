#include "options.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "rover/common/cli_config.hpp"
#include "rover/common/file.hpp"
#include "rover/common/log.hpp"
#include "rover/dds/cli.hpp"

namespace rover::op::app {
namespace {

struct SourceFlags {
  CLI::Option* mission = nullptr;
  CLI::Option* keyboard = nullptr;
  CLI::Option* joystick = nullptr;
  CLI::Option* idle = nullptr;
  CLI::Option* estop = nullptr;
  CLI::Option* clear_estop = nullptr;
  CLI::Option* list = nullptr;
};

// The declarative option table: every flag and where it goes.
SourceFlags AddOptions(CLI::App& app, OperatorConfig& config, Options& options) {
  SourceFlags f;
  app.add_option("--config", options.config_file, "TOML config file (see config/operator.toml)");
  f.mission = app.add_option("--mission", options.mission_file,
                             "play a mission script (operator/input/MISSION.md), then stop "
                             "and exit 0");
  f.keyboard =
      app.add_flag("--keyboard", options.keyboard, "keyboard teleop in this terminal (works in tmux/ssh)");
  f.joystick = app.add_option("--joystick", options.joystick_path,
                              "Linux joystick device, e.g. /dev/input/js0 (deadman button)");
  f.idle = app.add_flag("--idle", options.idle, "send no commands: dashboard/monitor only");
  f.estop = app.add_flag("--estop", options.estop, "send one e-stop ENGAGE and exit (0 = acknowledged)");
  f.clear_estop =
      app.add_flag("--clear-estop", options.clear_estop, "send one e-stop clear and exit (0 = acknowledged)");
  f.list =
      app.add_flag("--list", options.list,
                   "list the vehicles on this domain (id, mode, link age, rate, plant, course) and exit");
  app.add_option("--list-duration", options.list_s, "--list: listen this long [s]")
      ->check(CLI::Range(0.1, 600.0));
  app.add_option("--reason", options.reason, "reason text of --estop/--clear-estop");
  app.add_option("--estop-timeout", config.estop.ack_timeout_s,
                 "--estop/--clear-estop: wait this long for a reader and its ack [s]")
      ->check(CLI::Range(0.1, 120.0));
  app.add_flag("--hold", config.mission.hold, "after the mission keep sending stop until a signal");
  app.add_option("--vehicle-id", config.vehicle_id, "vehicle to command and monitor");
  app.add_option("--operator-id", config.operator_id, "operator_id of every command");
  app.add_option("--rate", config.command_rate_hz, "rt/rover/cmd rate [Hz]")->check(CLI::Range(1.0, 1000.0));
  app.add_flag("--assist-override,!--no-assist-override", config.assist_override,
               "the commands override the vehicle's speed assistance (docs/ASSIST.md)");
  app.add_option("--link-timeout", config.link.lost_timeout_s, "LINK LOST after no state for this long [s]")
      ->check(CLI::Range(0.01, 60.0));
  app.add_option_function<std::string>(
         "--state-stream",
         [&config](const std::string& v) { config.link.decimated_state = v == "decimated"; },
         "full: rt/rover/state (50 Hz); decimated: rt/rover/state/decimated (10 Hz), for a slow link")
      ->check(CLI::IsMember({"full", "decimated"}));
  app.add_flag_function(
      "--prediction,!--no-prediction", [&config](std::int64_t n) { config.link.prediction = n > 0; },
      "subscribe to rt/rover/prediction (default: with the full state stream only; too big for a radio "
      "link)");
  app.add_option("--bulk-limit", config.link.bulk_limit_kbit_s,
                 "cap of the dashboard frames on the wire [kbit/s], small packets (0 = no cap)")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--link-log-period", config.link.log_period_s,
                 "the link's figures in the log this often, and at exit [s] (0 = at exit only)")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--wait-for-vehicle", config.mission.wait_for_vehicle_s,
                 "mission: wait this long for the first state before giving up [s] (0 = start at once)")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--output-dir", config.dashboard.output_dir, "snapshot folder");
  app.add_option("--snapshot-period", config.dashboard.snapshot_period_s,
                 "PNG snapshot period [s] (0 = off; SIGUSR1 and exit still snap)")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--video", config.dashboard.video_file, "also write a video (MJPG .avi)");
  app.add_option("--video-fps", config.dashboard.video_fps, "video frame rate [Hz]")
      ->check(CLI::Range(0.1, 60.0));
  app.add_option("--publish-frames", config.dashboard.publish_frames_hz,
                 "JPEG frames on rt/rover/dashboard/compressed at this rate [Hz] (0 = off)")
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--log-level", config.log_level, "trace, debug, info, warn, error, off");
  rover::dds::AddDdsOptions(app, &options.dds);
  return f;
}

/// Exactly one source flag; returns it, or nothing after reporting the count.
std::optional<Source> ChooseSource(const SourceFlags& f) {
  const std::pair<CLI::Option*, Source> flags[] = {
      {f.mission, Source::kMission},   {f.keyboard, Source::kKeyboard},
      {f.joystick, Source::kJoystick}, {f.idle, Source::kIdle},
      {f.estop, Source::kEstopOnce},   {f.clear_estop, Source::kClearEstopOnce},
      {f.list, Source::kList}};
  int count = 0;
  Source source = Source::kIdle;
  for (const auto& [option, s] : flags) {
    if (option->count() > 0) {
      ++count;
      source = s;
    }
  }
  if (count != 1) {
    std::fprintf(stderr,
                 "rover-operator: choose exactly one of --mission FILE, --keyboard, --joystick DEV, "
                 "--idle, --estop, --clear-estop, --list (got %d)\nRun with --help for more information.\n",
                 count);
    return std::nullopt;
  }
  return source;
}

}  // namespace

std::optional<int> ParseCommandLine(int argc, char** argv, OperatorConfig* config, Options* options) {
  // Pass 1: the config file, so that flags (pass 2) override what it says.
  if (const auto code = rover::cli::LoadConfigFile(
          "rover-operator", argc, argv, &options->config_file,
          [&](const std::string& path) { return LoadOperatorConfigFile(path, config); }))
    return *code;
  CLI::App app{
      "rover-operator: drive the rover and see what it can push. Exactly one command\n"
      "source: --mission FILE, --keyboard, --joystick DEV or --idle (monitor only); or a\n"
      "one-shot --estop / --clear-estop. Publishes rt/rover/cmd at a steady rate, renders\n"
      "the traction dashboard to PNG snapshots (periodic, SIGUSR1, exit), optional video\n"
      "and JPEG frames on rt/rover/dashboard/compressed. Exit: 0 ok, 1 runtime error,\n"
      "2 usage/config error.",
      "rover-operator"};
  const SourceFlags flags = AddOptions(app, *config, *options);
  if (const int code = rover::dds::ParseCommandLine(app, argc, argv); code >= 0) return code;

  const auto source = ChooseSource(flags);
  if (!source) return 2;
  options->source = *source;
  if (const auto code = rover::cli::ParseLogLevel("rover-operator", config->log_level, &options->log_level))
    return *code;
  if (const rover::Status status = ValidateOperatorConfig(*config); !status.ok()) {
    std::fprintf(stderr, "rover-operator: %s\n", status.message().c_str());
    return rover::cli::kExitUsage;
  }
  return std::nullopt;
}

Result<rover::input::Mission> LoadMission(const std::string& path) {
  const auto text = rover::ReadFile(path);
  if (!text.ok()) return Annotate(text.status(), "mission file");
  auto parsed = rover::input::ParseMission(*text);
  if (!parsed.ok()) {
    // One bad line per line of the message, each after the file's name.
    std::string message = path + ": malformed mission:";
    std::istringstream lines(parsed.status().message());
    for (std::string line; std::getline(lines, line);) {
      message += '\n';
      message += path;
      message += ": ";
      message += line;
    }
    return Status(parsed.status().code(), message);
  }
  return parsed;
}

}  // namespace rover::op::app
