#include "rover/operator/config.hpp"

#include <fmt/format.h>

#include "rover/common/toml_config.hpp"

namespace rover::op {
namespace {
using config::CheckKnownKeys;
using config::ReadBool;
using config::ReadDouble;
using config::ReadInt;
using config::ReadString;

// A section that is present must be a table ("link = 3" is an error, not ignored).
bool Section(const toml::table& root, const char* name, const toml::table** out,
             std::string* error) {
  *out = root[name].as_table();
  if (*out == nullptr && root.contains(name)) {
    *error = fmt::format("{}: expected a table [{}]", name, name);
    return false;
  }
  return true;
}

bool ReadIntAs(const toml::table& t, std::string_view prefix, std::string_view key, long long min,
               long long max, int* out, std::string* error) {
  long long v = *out;
  if (!ReadInt(t, prefix, key, min, max, &v, error)) return false;
  *out = static_cast<int>(v);
  return true;
}

bool LoadAxis(const toml::table& t, const char* key, input::AxisMapping* axis,
              std::string* error) {
  const toml::table* a = t[key].as_table();
  if (a == nullptr) {
    if (t.contains(key)) {
      *error = fmt::format("joystick.{}: expected a table {{ axis = .., scale = .. }}", key);
      return false;
    }
    return true;
  }
  const std::string prefix = fmt::format("joystick.{}", key);
  return CheckKnownKeys(*a, prefix, {"axis", "scale"}, error) &&
         ReadIntAs(*a, prefix, "axis", -1, 255, &axis->axis, error) &&
         ReadDouble(*a, prefix, "scale", -5, 5, &axis->scale, error);
}
}  // namespace

bool LoadOperatorConfigFile(const std::string& path, OperatorConfig* out, std::string* error) {
  toml::table root;
  if (!config::ParseFile(path, &root, error)) return false;
  OperatorConfig c = *out;
  std::string e;
  auto fail = [&]() {
    *error = path + ": " + e;
    return false;
  };
  if (!CheckKnownKeys(root, "",
                      {"vehicle_id", "operator_id", "log_level", "command", "link", "estop",
                       "dashboard", "mission", "keyboard", "joystick"},
                      &e) ||
      !ReadString(root, "", "vehicle_id", &c.vehicle_id, &e) ||
      !ReadString(root, "", "operator_id", &c.operator_id, &e) ||
      !ReadString(root, "", "log_level", &c.log_level, &e)) {
    return fail();
  }
  const toml::table* t = nullptr;
  if (!Section(root, "command", &t, &e)) return fail();
  if (t != nullptr && (!CheckKnownKeys(*t, "command", {"rate_hz"}, &e) ||
                       !ReadDouble(*t, "command", "rate_hz", 1, 1000, &c.command_rate_hz, &e))) {
    return fail();
  }
  if (!Section(root, "link", &t, &e)) return fail();
  if (t != nullptr &&
      (!CheckKnownKeys(*t, "link", {"lost_timeout_s", "rate_window_s"}, &e) ||
       !ReadDouble(*t, "link", "lost_timeout_s", 0.01, 60, &c.link.lost_timeout_s, &e) ||
       !ReadDouble(*t, "link", "rate_window_s", 0.05, 60, &c.link.rate_window_s, &e))) {
    return fail();
  }
  if (!Section(root, "estop", &t, &e)) return fail();
  if (t != nullptr &&
      (!CheckKnownKeys(*t, "estop", {"heartbeat_period_s", "ack_timeout_s"}, &e) ||
       !ReadDouble(*t, "estop", "heartbeat_period_s", 0.05, 60, &c.estop.heartbeat_period_s, &e) ||
       !ReadDouble(*t, "estop", "ack_timeout_s", 0.1, 120, &c.estop.ack_timeout_s, &e))) {
    return fail();
  }
  if (!Section(root, "dashboard", &t, &e)) return fail();
  if (t != nullptr) {
    auto& d = c.dashboard;
    if (!CheckKnownKeys(*t, "dashboard",
                        {"output_dir", "snapshot_period_s", "video_file", "video_fps",
                         "publish_frames_hz", "jpeg_quality", "png_compression", "history_s"},
                        &e) ||
        !ReadString(*t, "dashboard", "output_dir", &d.output_dir, &e) ||
        !ReadDouble(*t, "dashboard", "snapshot_period_s", 0, 86400, &d.snapshot_period_s, &e) ||
        !ReadString(*t, "dashboard", "video_file", &d.video_file, &e) ||
        !ReadDouble(*t, "dashboard", "video_fps", 0.1, 60, &d.video_fps, &e) ||
        !ReadDouble(*t, "dashboard", "publish_frames_hz", 0, 60, &d.publish_frames_hz, &e) ||
        !ReadIntAs(*t, "dashboard", "jpeg_quality", 0, 100, &d.jpeg_quality, &e) ||
        !ReadIntAs(*t, "dashboard", "png_compression", 0, 9, &d.png_compression, &e) ||
        !ReadDouble(*t, "dashboard", "history_s", 1, 3600, &d.history_s, &e)) {
      return fail();
    }
  }
  if (!Section(root, "mission", &t, &e)) return fail();
  if (t != nullptr &&
      (!CheckKnownKeys(*t, "mission", {"wait_for_vehicle_s", "hold"}, &e) ||
       !ReadDouble(*t, "mission", "wait_for_vehicle_s", 0, 3600, &c.mission.wait_for_vehicle_s, &e) ||
       !ReadBool(*t, "mission", "hold", &c.mission.hold, &e))) {
    return fail();
  }
  if (!Section(root, "keyboard", &t, &e)) return fail();
  if (t != nullptr) {
    auto& k = c.keyboard;
    if (!CheckKnownKeys(*t, "keyboard",
                        {"linear_speed_mps", "angular_speed_radps", "vertical_fraction",
                         "max_linear_speed_mps", "max_angular_speed_radps", "key_timeout_s",
                         "first_press_hold_s"},
                        &e) ||
        !ReadDouble(*t, "keyboard", "linear_speed_mps", 0, 5, &k.linear_speed_mps, &e) ||
        !ReadDouble(*t, "keyboard", "angular_speed_radps", 0, 5, &k.angular_speed_radps, &e) ||
        !ReadDouble(*t, "keyboard", "vertical_fraction", 0, 1, &k.vertical_fraction, &e) ||
        !ReadDouble(*t, "keyboard", "max_linear_speed_mps", 0, 5, &k.max_linear_speed_mps, &e) ||
        !ReadDouble(*t, "keyboard", "max_angular_speed_radps", 0, 5, &k.max_angular_speed_radps,
                    &e) ||
        !ReadDouble(*t, "keyboard", "key_timeout_s", 0.02, 5, &k.key_timeout_s, &e) ||
        !ReadDouble(*t, "keyboard", "first_press_hold_s", 0, 5, &k.first_press_hold_s, &e)) {
      return fail();
    }
  }
  if (!Section(root, "joystick", &t, &e)) return fail();
  if (t != nullptr) {
    auto& j = c.joystick;
    if (!CheckKnownKeys(*t, "joystick",
                        {"vx", "wz", "vz", "wy", "deadzone", "deadman_button", "estop_button",
                         "clear_estop_button"},
                        &e) ||
        !LoadAxis(*t, "vx", &j.vx, &e) || !LoadAxis(*t, "wz", &j.wz, &e) ||
        !LoadAxis(*t, "vz", &j.vz, &e) || !LoadAxis(*t, "wy", &j.wy, &e) ||
        !ReadDouble(*t, "joystick", "deadzone", 0, 0.95, &j.deadzone, &e) ||
        !ReadIntAs(*t, "joystick", "deadman_button", 0, 255, &j.deadman_button, &e) ||
        !ReadIntAs(*t, "joystick", "estop_button", -1, 255, &j.estop_button, &e) ||
        !ReadIntAs(*t, "joystick", "clear_estop_button", -1, 255, &j.clear_estop_button, &e)) {
      return fail();
    }
  }
  *out = std::move(c);
  return true;
}

bool ValidateOperatorConfig(const OperatorConfig& c, std::string* error) {
  if (c.vehicle_id.empty()) {
    *error = "vehicle_id must not be empty";
    return false;
  }
  if (c.operator_id.empty()) {
    *error = "operator_id must not be empty";
    return false;
  }
  if (c.dashboard.output_dir.empty()) {
    *error = "dashboard.output_dir must not be empty";
    return false;
  }
  if (c.keyboard.linear_speed_mps > c.keyboard.max_linear_speed_mps ||
      c.keyboard.angular_speed_radps > c.keyboard.max_angular_speed_radps) {
    *error = "keyboard: the initial speeds must not exceed the max speeds";
    return false;
  }
  const int buttons[] = {c.joystick.deadman_button, c.joystick.estop_button,
                         c.joystick.clear_estop_button};
  if (buttons[0] == buttons[1] || buttons[0] == buttons[2] ||
      (buttons[1] >= 0 && buttons[1] == buttons[2])) {
    *error = "joystick: deadman, estop and clear_estop buttons must differ";
    return false;
  }
  return true;
}

}  // namespace rover::op
