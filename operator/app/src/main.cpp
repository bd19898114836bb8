// rover-operator: how a person drives the rover and sees what it can push.
// One command source (--mission FILE, --keyboard, --joystick DEV or --idle)
// published on rt/rover/cmd at a steady rate; the vehicle's state, description
// and diagnostics rendered as the traction dashboard (PNG snapshots, optional
// video and JPEG frames on DDS); link health with LINK LOST / restored logs.
// One-shot --estop / --clear-estop send the e-stop message and exit; --list prints
// the vehicles it hears (list_vehicles.cpp).
// The parts: options.cpp (command line), command_sources.cpp (one class per
// source), subscriptions.cpp, dashboard_output.cpp (render thread), run.cpp
// (command loop, stop on exit), estop_once.cpp.
//
// Exit codes: 0 ok (mission finished, signal, one-shot acknowledged), 1 runtime
// error (DDS, device, no vehicle, e-stop not acknowledged), 2 usage or
// configuration error (flags, config file, malformed mission file).
#include <csignal>
#include <cstdio>
#include <exception>

#include "app_state.hpp"
#include "options.hpp"
#include "rover/common/cli_config.hpp"
#include "rover/common/log.hpp"
#include "run.hpp"

namespace rover::op::app {

std::atomic<bool> g_stop{false};
std::atomic<bool> g_snapshot_request{false};

namespace {
extern "C" void OnStopSignal(int) { g_stop.store(true); }
extern "C" void OnUsr1(int) { g_snapshot_request.store(true); }
}  // namespace

void InstallSignalHandlers() {
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  std::signal(SIGUSR1, OnUsr1);
}

const char* SourceName(Source s) {
  switch (s) {
    case Source::kMission: return "mission";
    case Source::kKeyboard: return "keyboard";
    case Source::kJoystick: return "joystick";
    case Source::kIdle: return "idle";
    case Source::kEstopOnce: return "estop";
    case Source::kClearEstopOnce: return "clear-estop";
    case Source::kList: return "list";
  }
  return "?";
}

}  // namespace rover::op::app

int main(int argc, char** argv) {
  namespace app = rover::op::app;
  rover::op::OperatorConfig config;
  app::Options options;
  if (const auto code = app::ParseCommandLine(argc, argv, &config, &options)) return *code;
  std::optional<rover::input::Mission> mission;
  if (options.source == app::Source::kMission) {
    auto loaded = app::LoadMission(options.mission_file);
    if (!loaded.ok()) {
      std::fprintf(stderr, "rover-operator: %s\n", loaded.status().message().c_str());
      return rover::cli::kExitUsage;
    }
    mission = std::move(loaded).value();
  }
  rover::log::Init("rover-operator", options.log_level);
  app::InstallSignalHandlers();
  try {
    if (options.source == app::Source::kEstopOnce || options.source == app::Source::kClearEstopOnce) {
      return app::RunEstopOnce(config, options, options.source == app::Source::kEstopOnce);
    }
    if (options.source == app::Source::kList) return app::RunList(config, options);
    return app::Run(config, options, std::move(mission));
  } catch (const std::exception& e) {
    ROVER_LOG_ERROR("fatal: {}", e.what());
    return 1;
  }
}
