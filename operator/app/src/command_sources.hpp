#pragma once
// rover-operator's command sources behind one interface: the loop polls the
// chosen source once per command period and publishes what it says.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "app_state.hpp"
#include "rover/common/status.hpp"
#include "rover/input/command.hpp"
#include "rover/input/mission.hpp"

namespace rover::op::app {

/// Where a source's e-stop requests go (rt/rover/estop); `why` is logged. A
/// request that did not go out is an error (already logged), which the source
/// acts on: a mission ends, the keyboard and joystick show it until one goes out.
class EstopSender {
 public:
  virtual ~EstopSender() = default;
  [[nodiscard]] virtual Status Send(rover::input::EstopAction action, const std::string& why) = 0;
};

/// What one poll of a source asks for.
struct SourcePoll {
  rover::input::Command command;  ///< disabled zero unless the source says otherwise
  bool quit = false;              ///< leave the loop (then send stop and exit)
  int exit_code = 0;              ///< the process's exit code when quit
};

class CommandSource {
 public:
  virtual ~CommandSource() = default;
  /// The loop's start (monotonic [ns]); source times count from it.
  void Start(int64_t start_ns) { start_ns_ = start_ns; }
  /// Once per command period, at monotonic time now_ns.
  [[nodiscard]] virtual SourcePoll Poll(int64_t now_ns) = 0;
  /// What the dashboard shows next to the source name, e.g. "segment 3/7".
  [[nodiscard]] const std::string& detail() const { return detail_; }

 protected:
  [[nodiscard]] double SecondsSinceStart(int64_t now_ns) const;
  int64_t start_ns_ = 0;
  std::string detail_;
};

/// The source that options.source names, or null after logging why (then
/// *exit_code says how to exit). Idle and the one-shot e-stops give the
/// monitor-only source that sends nothing.
[[nodiscard]] std::unique_ptr<CommandSource> MakeCommandSource(const OperatorConfig& config,
                                                               const Options& options,
                                                               std::optional<rover::input::Mission> mission,
                                                               Shared& shared, EstopSender& estops,
                                                               int* exit_code);

}  // namespace rover::op::app
