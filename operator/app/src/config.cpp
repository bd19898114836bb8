#include "rover/operator/config.hpp"

#include "rover/common/format.hpp"
#include "rover/common/toml_config.hpp"

namespace rover::op {
namespace {
using config::CheckKnownKeys;
using config::ReadBool;
using config::ReadDouble;
using config::ReadInt;
using config::ReadString;

Status Invalid(std::string message) { return Status(StatusCode::kInvalidArgument, std::move(message)); }

// A section that is present must be a table ("link = 3" is an error, not ignored).
Status Section(const toml::table& root, const char* name, const toml::table** out) {
  *out = root[name].as_table();
  if (*out == nullptr && root.contains(name)) {
    return Invalid(fmt::format("{}: expected a table [{}]", name, name));
  }
  return Status::Ok();
}

Status ReadIntAs(const toml::table& t, std::string_view prefix, std::string_view key, long long min,
                 long long max, int* out) {
  long long v = *out;
  ROVER_RETURN_IF_ERROR(ReadInt(t, prefix, key, min, max, &v));
  *out = static_cast<int>(v);
  return Status::Ok();
}

Status LoadAxis(const toml::table& t, const char* key, input::AxisMapping* axis) {
  const toml::table* a = t[key].as_table();
  if (a == nullptr) {
    if (t.contains(key)) {
      return Invalid(fmt::format("joystick.{}: expected a table {{ axis = .., scale = .. }}", key));
    }
    return Status::Ok();
  }
  const std::string prefix = fmt::format("joystick.{}", key);
  return FirstError({CheckKnownKeys(*a, prefix, {"axis", "scale"}),
                     ReadIntAs(*a, prefix, "axis", -1, 255, &axis->axis),
                     ReadDouble(*a, prefix, "scale", -5, 5, &axis->scale)});
}

// link.state_stream: "full" (rt/rover/state) or "decimated" (rt/rover/state/decimated).
Status ReadStateStream(const toml::table& t, bool* decimated) {
  std::string stream = *decimated ? "decimated" : "full";
  ROVER_RETURN_IF_ERROR(ReadString(t, "link", "state_stream", &stream));
  if (stream != "full" && stream != "decimated") {
    return Invalid(fmt::format("link.state_stream: expected \"full\" or \"decimated\", got \"{}\"", stream));
  }
  *decimated = stream == "decimated";
  return Status::Ok();
}

// The loader proper; LoadOperatorConfigFile prefixes its errors with the file.
Status LoadTables(const toml::table& root, OperatorConfig& c) {
  ROVER_RETURN_IF_ERROR(FirstError(
      {CheckKnownKeys(root, "",
                      {"vehicle_id", "operator_id", "log_level", "command", "link", "estop", "dashboard",
                       "mission", "keyboard", "joystick"}),
       ReadString(root, "", "vehicle_id", &c.vehicle_id), ReadString(root, "", "operator_id", &c.operator_id),
       ReadString(root, "", "log_level", &c.log_level)}));
  const toml::table* t = nullptr;
  ROVER_RETURN_IF_ERROR(Section(root, "command", &t));
  if (t != nullptr) {
    ROVER_RETURN_IF_ERROR(FirstError({CheckKnownKeys(*t, "command", {"rate_hz", "assist_override"}),
                                      ReadDouble(*t, "command", "rate_hz", 1, 1000, &c.command_rate_hz),
                                      ReadBool(*t, "command", "assist_override", &c.assist_override)}));
  }
  ROVER_RETURN_IF_ERROR(Section(root, "link", &t));
  if (t != nullptr) {
    ROVER_RETURN_IF_ERROR(
        FirstError({CheckKnownKeys(*t, "link",
                                   {"lost_timeout_s", "rate_window_s", "state_stream", "bulk_limit_kbit_s",
                                    "log_period_s", "prediction"}),
                    ReadDouble(*t, "link", "lost_timeout_s", 0.01, 60, &c.link.lost_timeout_s),
                    ReadDouble(*t, "link", "rate_window_s", 0.05, 60, &c.link.rate_window_s),
                    ReadStateStream(*t, &c.link.decimated_state),
                    ReadDouble(*t, "link", "bulk_limit_kbit_s", 0, 1e6, &c.link.bulk_limit_kbit_s),
                    ReadDouble(*t, "link", "log_period_s", 0, 86400, &c.link.log_period_s)}));
    if (t->contains("prediction")) {
      bool prediction = true;
      ROVER_RETURN_IF_ERROR(ReadBool(*t, "link", "prediction", &prediction));
      c.link.prediction = prediction;
    }
  }
  ROVER_RETURN_IF_ERROR(Section(root, "estop", &t));
  if (t != nullptr) {
    ROVER_RETURN_IF_ERROR(
        FirstError({CheckKnownKeys(*t, "estop", {"heartbeat_period_s", "ack_timeout_s"}),
                    ReadDouble(*t, "estop", "heartbeat_period_s", 0.05, 60, &c.estop.heartbeat_period_s),
                    ReadDouble(*t, "estop", "ack_timeout_s", 0.1, 120, &c.estop.ack_timeout_s)}));
  }
  ROVER_RETURN_IF_ERROR(Section(root, "dashboard", &t));
  if (t != nullptr) {
    auto& d = c.dashboard;
    ROVER_RETURN_IF_ERROR(
        FirstError({CheckKnownKeys(*t, "dashboard",
                                   {"output_dir", "snapshot_period_s", "video_file", "video_fps",
                                    "publish_frames_hz", "jpeg_quality", "png_compression", "history_s"}),
                    ReadString(*t, "dashboard", "output_dir", &d.output_dir),
                    ReadDouble(*t, "dashboard", "snapshot_period_s", 0, 86400, &d.snapshot_period_s),
                    ReadString(*t, "dashboard", "video_file", &d.video_file),
                    ReadDouble(*t, "dashboard", "video_fps", 0.1, 60, &d.video_fps),
                    ReadDouble(*t, "dashboard", "publish_frames_hz", 0, 60, &d.publish_frames_hz),
                    ReadIntAs(*t, "dashboard", "jpeg_quality", 0, 100, &d.jpeg_quality),
                    ReadIntAs(*t, "dashboard", "png_compression", 0, 9, &d.png_compression),
                    ReadDouble(*t, "dashboard", "history_s", 1, 3600, &d.history_s)}));
  }
  ROVER_RETURN_IF_ERROR(Section(root, "mission", &t));
  if (t != nullptr) {
    ROVER_RETURN_IF_ERROR(
        FirstError({CheckKnownKeys(*t, "mission", {"wait_for_vehicle_s", "hold"}),
                    ReadDouble(*t, "mission", "wait_for_vehicle_s", 0, 3600, &c.mission.wait_for_vehicle_s),
                    ReadBool(*t, "mission", "hold", &c.mission.hold)}));
  }
  ROVER_RETURN_IF_ERROR(Section(root, "keyboard", &t));
  if (t != nullptr) {
    auto& k = c.keyboard;
    ROVER_RETURN_IF_ERROR(
        FirstError({CheckKnownKeys(*t, "keyboard",
                                   {"linear_speed_mps", "angular_speed_radps", "vertical_fraction",
                                    "max_linear_speed_mps", "max_angular_speed_radps", "key_timeout_s",
                                    "first_press_hold_s"}),
                    ReadDouble(*t, "keyboard", "linear_speed_mps", 0, 5, &k.linear_speed_mps),
                    ReadDouble(*t, "keyboard", "angular_speed_radps", 0, 5, &k.angular_speed_radps),
                    ReadDouble(*t, "keyboard", "vertical_fraction", 0, 1, &k.vertical_fraction),
                    ReadDouble(*t, "keyboard", "max_linear_speed_mps", 0, 5, &k.max_linear_speed_mps),
                    ReadDouble(*t, "keyboard", "max_angular_speed_radps", 0, 5, &k.max_angular_speed_radps),
                    ReadDouble(*t, "keyboard", "key_timeout_s", 0.02, 5, &k.key_timeout_s),
                    ReadDouble(*t, "keyboard", "first_press_hold_s", 0, 5, &k.first_press_hold_s)}));
  }
  ROVER_RETURN_IF_ERROR(Section(root, "joystick", &t));
  if (t != nullptr) {
    auto& j = c.joystick;
    ROVER_RETURN_IF_ERROR(
        FirstError({CheckKnownKeys(*t, "joystick",
                                   {"vx", "wz", "vz", "wy", "deadzone", "deadman_button", "estop_button",
                                    "clear_estop_button"}),
                    LoadAxis(*t, "vx", &j.vx), LoadAxis(*t, "wz", &j.wz), LoadAxis(*t, "vz", &j.vz),
                    LoadAxis(*t, "wy", &j.wy), ReadDouble(*t, "joystick", "deadzone", 0, 0.95, &j.deadzone),
                    ReadIntAs(*t, "joystick", "deadman_button", 0, 255, &j.deadman_button),
                    ReadIntAs(*t, "joystick", "estop_button", -1, 255, &j.estop_button),
                    ReadIntAs(*t, "joystick", "clear_estop_button", -1, 255, &j.clear_estop_button)}));
  }
  return Status::Ok();
}

}  // namespace

Status LoadOperatorConfigFile(const std::string& path, OperatorConfig* out) {
  auto root = config::ParseFile(path);
  if (!root.ok()) return root.status();
  OperatorConfig c = *out;
  ROVER_RETURN_IF_ERROR(Annotate(LoadTables(*root, c), path));
  *out = std::move(c);
  return Status::Ok();
}

Status ValidateOperatorConfig(const OperatorConfig& c) {
  if (c.vehicle_id.empty()) {
    return Invalid("vehicle_id must not be empty");
  }
  if (c.operator_id.empty()) {
    return Invalid("operator_id must not be empty");
  }
  if (c.dashboard.output_dir.empty()) {
    return Invalid("dashboard.output_dir must not be empty");
  }
  if (c.keyboard.linear_speed_mps > c.keyboard.max_linear_speed_mps) {
    return Invalid(
        fmt::format("keyboard.linear_speed_mps ({}) must not exceed keyboard.max_linear_speed_mps ({})",
                    c.keyboard.linear_speed_mps, c.keyboard.max_linear_speed_mps));
  }
  if (c.keyboard.angular_speed_radps > c.keyboard.max_angular_speed_radps) {
    return Invalid(
        fmt::format("keyboard.angular_speed_radps ({}) must not exceed keyboard.max_angular_speed_radps ({})",
                    c.keyboard.angular_speed_radps, c.keyboard.max_angular_speed_radps));
  }
  const int buttons[] = {c.joystick.deadman_button, c.joystick.estop_button, c.joystick.clear_estop_button};
  if (buttons[0] == buttons[1] || buttons[0] == buttons[2] || (buttons[1] >= 0 && buttons[1] == buttons[2])) {
    return Invalid("joystick: deadman, estop and clear_estop buttons must differ");
  }
  return Status::Ok();
}

}  // namespace rover::op
