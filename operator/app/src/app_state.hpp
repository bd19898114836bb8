#pragma once
// rover-operator internals shared by its parts: the signal flags, the
// command source choice and what the DDS callbacks, the command loop and the
// render thread share.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include "rover/common/log.hpp"
#include "rover/dashboard/dashboard_input.hpp"
#include "rover/dds/cli_options.hpp"
#include "rover/operator/config.hpp"
#include "rover/operator/link_health.hpp"
#include "rover_msgs.h"

namespace rover::op::app {

/// Set by SIGINT / SIGTERM (stop) and SIGUSR1 (snapshot now).
extern std::atomic<bool> g_stop;
extern std::atomic<bool> g_snapshot_request;
void InstallSignalHandlers();

enum class Source { kMission, kKeyboard, kJoystick, kIdle, kEstopOnce, kClearEstopOnce, kList };
[[nodiscard]] const char* SourceName(Source s);

/// The flags that are not part of OperatorConfig.
struct Options {
  std::string config_file;
  std::string mission_file;
  std::string joystick_path;
  bool keyboard = false;
  bool idle = false;
  bool estop = false;
  bool clear_estop = false;
  bool list = false;
  double list_s = 2.0;  ///< --list: listen this long
  std::string reason;
  rover::dds::DdsCliOptions dds;
  Source source = Source::kIdle;
  rover::log::Level log_level{};
};

// What the DDS callbacks (listener threads), the command loop and the render
// thread share. One mutex: every critical section is a few copies.
struct Shared {
  explicit Shared(const OperatorConfig& c)
      : history(static_cast<std::size_t>(std::max(1.0, c.dashboard.history_s * 50.0))),
        link(c.link.lost_timeout_s, c.link.rate_window_s),
        command_rate(c.link.rate_window_s) {}
  std::mutex mutex;
  rover::dashboard::VehicleView state;
  rover::dashboard::DescriptionView description;
  rover::dashboard::DiagnosticsView diagnostics;
  rover::dashboard::PredictionView prediction;
  int64_t prediction_received_mono_ns = 0;  ///< when `prediction` arrived (its age on the dashboard)
  rover::dashboard::History history;
  LinkMonitor link;
  RateMeter command_rate;
  uint64_t commands_sent = 0;
  std::string input_detail;
  bool have_mode = false;
  msg::VehicleMode last_mode = msg::MODE_STARTING;
  std::string last_detail;
  bool last_estop = false;
};

}  // namespace rover::op::app
