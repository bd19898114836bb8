#include "command_sources.hpp"

#include <cstdio>

#include "rover/common/exit_code.hpp"
#include "rover/common/clock.hpp"
#include "rover/common/format.hpp"
#include "rover/common/log.hpp"
#include "rover/input/joystick.hpp"
#include "rover/input/keyboard_teleop.hpp"
#include "rover/input/raw_terminal.hpp"
#include "rover/operator/commands.hpp"
#include "rover/operator/render_schedule.hpp"

namespace rover::op::app {
namespace {

using rover::NsToS;

// A teleop source's e-stop request that did not go out is shown next to the
// source on the dashboard until one goes out (the operator presses again to retry).
class EstopFailure {
 public:
  void Request(EstopSender& estops, rover::input::EstopAction action, const char* why) {
    if (action != rover::input::EstopAction::kNone) failed_ = !estops.Send(action, why).ok();
  }
  [[nodiscard]] std::string Suffix() const { return failed_ ? " | E-STOP NOT SENT" : ""; }

 private:
  bool failed_ = false;
};

class IdleSource final : public CommandSource {
 public:
  IdleSource() { detail_ = "monitor only"; }
  SourcePoll Poll(int64_t) override { return {}; }
};

// The mission clock starts at the first state of the vehicle (or at once when
// wait_for_vehicle_s is 0); no state within wait_for_vehicle_s is exit 1.
class MissionSource final : public CommandSource {
 public:
  MissionSource(rover::input::Mission mission, const OperatorConfig& config, Shared& shared,
                EstopSender& estops)
      : player_(std::move(mission)), config_(config), shared_(shared), estops_(estops) {}

  SourcePoll Poll(int64_t now) override {
    if (!started_) return WaitForVehicle(now);
    SourcePoll poll;
    const auto out = player_.Update(NsToS(now - mission_start_ns_));
    for (const auto action : out.estop_actions) {
      // The mission's e-stop step did not happen: the rest of it must not run.
      if (const Status sent = estops_.Send(action, "mission segment"); !sent.ok()) {
        ROVER_LOG_ERROR("mission aborted: {}; stop sent", sent.message());
        detail_ = "aborted: e-stop not sent";
        poll.quit = true;
        poll.exit_code = 1;
        return poll;
      }
    }
    if (out.segment_index != last_segment_) {
      last_segment_ = out.segment_index;
      if (out.segment_index) {
        const auto p = VehiclePosition();
        ROVER_LOG_INFO("mission {} (vehicle at x={:.2f} z={:.2f} m)",
                       DescribeSegment(player_.mission(), *out.segment_index), p.x, p.z);
      }
    }
    poll.command = out.command;
    if (out.finished) {
      if (!done_logged_) {
        const auto p = VehiclePosition();
        ROVER_LOG_INFO("mission finished after {:.1f} s (vehicle at x={:.2f} z={:.2f} m): stop sent{}",
                       NsToS(now - mission_start_ns_), p.x, p.z,
                       config_.mission.hold ? "; holding (stop until a signal)" : "");
        done_logged_ = true;
      }
      if (!config_.mission.hold) poll.quit = true;
      detail_ = "finished";
    } else {
      detail_ = out.segment_index
                    ? fmt::format("segment {}/{}", *out.segment_index + 1, player_.mission().segments.size())
                    : "";
    }
    return poll;
  }

 private:
  SourcePoll WaitForVehicle(int64_t now) {
    SourcePoll poll;
    bool ever = false;
    {
      std::lock_guard<std::mutex> lock(shared_.mutex);
      ever = shared_.link.ever_received();
    }
    if (ever || config_.mission.wait_for_vehicle_s <= 0.0) {
      started_ = true;
      mission_start_ns_ = now;
      ROVER_LOG_INFO("mission start: {} segment(s), {:.1f} s", player_.mission().segments.size(),
                     player_.TotalDurationS());
    } else if (SecondsSinceStart(now) > config_.mission.wait_for_vehicle_s) {
      ROVER_LOG_ERROR("no state from vehicle '{}' within {} s; mission not started", config_.vehicle_id,
                      config_.mission.wait_for_vehicle_s);
      poll.quit = true;
      poll.exit_code = 1;
    }
    detail_ = "waiting for the vehicle";
    return poll;
  }

  rover::dashboard::Vec3 VehiclePosition() {
    std::lock_guard<std::mutex> lock(shared_.mutex);
    return shared_.state.position_w_m;
  }

  rover::input::MissionPlayer player_;
  const OperatorConfig& config_;
  Shared& shared_;
  EstopSender& estops_;
  bool started_ = false;
  int64_t mission_start_ns_ = 0;
  std::optional<std::size_t> last_segment_;
  bool done_logged_ = false;
};

// Keys from this terminal (raw mode while the source lives: the destructor
// restores the terminal before the last log lines).
class KeyboardSource final : public CommandSource {
 public:
  KeyboardSource(const OperatorConfig& config, std::unique_ptr<rover::input::RawTerminal> terminal,
                 EstopSender& estops)
      : terminal_(std::move(terminal)), keyboard_(config.keyboard), estops_(estops) {}
  void PrintHelp() const {
    std::fprintf(stderr, "%s\r\n%s\r\n", rover::input::KeyboardTeleop::HelpText(),
                 keyboard_.StatusLine().c_str());
  }

  SourcePoll Poll(int64_t now) override {
    const double t_s = SecondsSinceStart(now);
    while (const auto key = terminal_->ReadKey()) {
      const auto effect = keyboard_.OnKey(*key, t_s);
      if (effect == rover::input::KeyEffect::kSpeedChange) {
        std::fprintf(stderr, "%s\r\n", keyboard_.StatusLine().c_str());
      }
    }
    estop_.Request(estops_, keyboard_.TakeEstopAction(), "keyboard");
    SourcePoll poll;
    poll.command = keyboard_.CommandAt(t_s);
    poll.quit = keyboard_.quit_requested();
    detail_ = keyboard_.StatusLine() + estop_.Suffix();
    return poll;
  }

 private:
  std::unique_ptr<rover::input::RawTerminal> terminal_;
  rover::input::KeyboardTeleop keyboard_;
  EstopSender& estops_;
  EstopFailure estop_;
};

// A Linux joystick with a deadman button; a failed device stops the rover and
// is reopened every second.
class JoystickSource final : public CommandSource {
 public:
  JoystickSource(const OperatorConfig& config, std::string path,
                 std::unique_ptr<rover::input::JoystickDevice> device, EstopSender& estops)
      : path_(std::move(path)), device_(std::move(device)), joystick_(config.joystick), estops_(estops) {}

  SourcePoll Poll(int64_t now) override {
    if (joystick_.stream_failed()) {
      Reopen(now);
    } else {
      joystick_.Poll(*device_);
    }
    estop_.Request(estops_, joystick_.TakeEstopAction(), "joystick");
    SourcePoll poll;
    poll.command = joystick_.CurrentCommand();
    detail_ = std::string(joystick_.deadman_held() ? "deadman held" : "deadman released") + estop_.Suffix();
    return poll;
  }

 private:
  void Reopen(int64_t now) {
    if (!failed_logged_) {
      ROVER_LOG_ERROR("joystick {}: device failed; stopped, retrying every second", path_);
      failed_logged_ = true;
    }
    if (now < retry_ns_) return;
    retry_ns_ = now + 1'000'000'000;
    auto reopened = rover::input::JoystickDevice::Open(path_);
    if (!reopened.ok()) return;
    device_ = std::move(reopened).value();
    joystick_.Reset();
    failed_logged_ = false;
    ROVER_LOG_INFO("joystick {} reopened; press the deadman to drive", path_);
  }

  std::string path_;
  std::unique_ptr<rover::input::JoystickDevice> device_;
  rover::input::JoystickTeleop joystick_;
  EstopSender& estops_;
  EstopFailure estop_;
  bool failed_logged_ = false;
  int64_t retry_ns_ = 0;
};

}  // namespace

double CommandSource::SecondsSinceStart(int64_t now_ns) const { return NsToS(now_ns - start_ns_); }

std::unique_ptr<CommandSource> MakeCommandSource(const OperatorConfig& config, const Options& options,
                                                 std::optional<rover::input::Mission> mission, Shared& shared,
                                                 EstopSender& estops, int* exit_code) {
  switch (options.source) {
    case Source::kMission:
      return std::make_unique<MissionSource>(std::move(*mission), config, shared, estops);
    case Source::kKeyboard: {
      auto terminal = rover::input::RawTerminal::Open(0);
      if (!terminal.ok()) {
        ROVER_LOG_ERROR("--keyboard needs a terminal on stdin: {}", terminal.status().message());
        *exit_code = rover::cli::kExitUsage;
        return nullptr;
      }
      auto keyboard = std::make_unique<KeyboardSource>(config, std::move(terminal).value(), estops);
      keyboard->PrintHelp();
      return keyboard;
    }
    case Source::kJoystick: {
      auto device = rover::input::JoystickDevice::Open(options.joystick_path);
      if (!device.ok()) {
        ROVER_LOG_ERROR("joystick: {}", device.status().message());
        *exit_code = rover::cli::kExitRuntime;
        return nullptr;
      }
      auto joystick =
          std::make_unique<JoystickSource>(config, options.joystick_path, std::move(device).value(), estops);
      ROVER_LOG_INFO("joystick {}: hold button {} (deadman) to drive", options.joystick_path,
                     config.joystick.deadman_button);
      return joystick;
    }
    default: return std::make_unique<IdleSource>();
  }
}

}  // namespace rover::op::app
