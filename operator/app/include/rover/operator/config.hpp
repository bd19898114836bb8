#pragma once
// rover-operator's configuration: a TOML file (config/operator.toml documents
// every key and its default) loaded first, then command-line flags override it.
// Pure: no DDS, no files other than the one read.
#include <optional>
#include <string>

#include "rover/common/status.hpp"

#include "rover/input/joystick.hpp"
#include "rover/input/keyboard_teleop.hpp"

namespace rover::op {

struct DashboardConfig {
  std::string output_dir = "operator-output";  ///< PNG snapshots go here (created if missing)
  double snapshot_period_s = 2.0;  ///< PNG every this long [s]; 0 = off (SIGUSR1 and exit still snap)
  std::string video_file;          ///< "" = no video; MJPG in an .avi (path as given)
  double video_fps = 5.0;          ///< video frame rate [Hz]
  double publish_frames_hz = 0.0;  ///< JPEG frames on rt/rover/dashboard/compressed [Hz]; 0 = off
  int jpeg_quality = 80;           ///< 0..100
  int png_compression = 1;         ///< 0..9 (1: fast)
  double history_s = 30.0;         ///< sigma timeline memory [s]
};

struct LinkConfig {
  double lost_timeout_s = 0.5;  ///< no state for longer than this -> LINK LOST
  double rate_window_s = 1.0;   ///< state/command rates are counted over this window [s]
  /// Subscribe to rt/rover/state/decimated (the vehicle's 10 Hz copy) instead of the
  /// 50 Hz rt/rover/state: for a slow link (docs/DEPLOYMENT.md). TOML: state_stream.
  bool decimated_state = false;
  /// Subscribe to the vehicle's margin prediction (rt/rover/prediction). Unset: with the
  /// full state stream, not with the decimated one: a slow link has no room for it
  /// (docs/DEPLOYMENT.md "Teleop over a radio link"). TOML: prediction.
  std::optional<bool> prediction;
  [[nodiscard]] bool SubscribesPrediction() const { return prediction.value_or(!decimated_state); }
  /// Cap of the bulk writers (dashboard frames) [kbit/s]: they go through a flow
  /// controller in packets of at most a few hundred bytes, so a command never queues
  /// behind a whole frame; 0 = no cap.
  double bulk_limit_kbit_s = 0.0;
  double log_period_s =
      10.0;  ///< the link's figures in the log this often, and at exit [s]; 0 = at exit only
};

struct EstopConfig {
  double heartbeat_period_s = 1.0;  ///< re-send the current e-stop sample (same seq) this often
  double ack_timeout_s = 5.0;       ///< one-shot --estop/--clear-estop: wait this long for a
                                    ///< vehicle reader to match and acknowledge
};

struct MissionConfig {
  /// The mission clock starts at the first state of the vehicle; give up
  /// (exit 1) when none arrives within this long [s]. 0 = start at once.
  double wait_for_vehicle_s = 10.0;
  bool hold = false;  ///< after the last segment keep sending stop until a signal
};

struct OperatorConfig {
  std::string vehicle_id = "rover1";
  std::string operator_id = "operator";
  std::string log_level = "info";
  double command_rate_hz = 50.0;  ///< rt/rover/cmd publish rate (absolute deadlines)
  /// Every command overrides the vehicle's speed assistance (docs/ASSIST.md).
  bool assist_override = false;
  LinkConfig link;
  EstopConfig estop;
  DashboardConfig dashboard;
  MissionConfig mission;
  input::KeyboardTeleopOptions keyboard;
  input::JoystickTeleopOptions joystick;
};

/// Loads a TOML file over the defaults in *config. The error reads "file:line:col: ..."
/// for syntax errors (kParseError), "file: key: ..." for bad values and unknown keys
/// (kInvalidArgument); *config is unchanged on failure.
[[nodiscard]] Status LoadOperatorConfigFile(const std::string& path, OperatorConfig* config);

/// Cross-field checks after the flags were applied.
[[nodiscard]] Status ValidateOperatorConfig(const OperatorConfig& config);

}  // namespace rover::op
