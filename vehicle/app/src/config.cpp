#include "rover/vehicle/config.hpp"

#include <fmt/format.h>

#include "rover/common/toml_config.hpp"
#include "rover/model/config.hpp"

namespace rover::vehicle {
namespace {
using config::CheckKnownKeys;
using config::ReadBool;
using config::ReadDouble;
using config::ReadInt;
using config::ReadString;

bool LoadLimits(const toml::table& t, control::TwistLimits* limits, std::string* error) {
  if (!CheckKnownKeys(t, "limits", {"wx", "wy", "wz", "vx", "vy", "vz"}, error)) return false;
  for (std::size_t i = 0; i < 6; ++i) {
    const char* axis = control::kAxisNames[i];
    const toml::table* a = t[axis].as_table();
    if (a == nullptr) {
      if (t.contains(axis)) {
        *error = fmt::format("limits.{}: expected a table {{ max = .., accel = .., decel = .. }}", axis);
        return false;
      }
      continue;
    }
    const std::string prefix = fmt::format("limits.{}", axis);
    auto& lim = limits->axes[i];
    if (!CheckKnownKeys(*a, prefix, {"max", "accel", "decel", "stop_decel"}, error) ||
        !ReadDouble(*a, prefix, "max", 0, 10, &lim.max_abs, error) ||
        !ReadDouble(*a, prefix, "accel", 0, 1000, &lim.max_accel, error) ||
        !ReadDouble(*a, prefix, "decel", 0, 1000, &lim.max_decel, error) ||
        !ReadDouble(*a, prefix, "stop_decel", 0, 1000, &lim.stop_decel, error)) {
      return false;
    }
  }
  return true;
}
}  // namespace

// An angle given in degrees (0..180) into radians.
static bool ReadDegrees(const toml::table& t, const char* table, const char* key, double* rad,
                 std::string* e) {
  double deg = *rad * 180.0 / 3.14159265358979323846;
  if (!ReadDouble(t, table, key, 0, 180, &deg, e)) return false;
  *rad = deg * 3.14159265358979323846 / 180.0;
  return true;
}

bool LoadVehicleConfigFile(const std::string& path, VehicleConfig* out, std::string* error) {
  toml::table root;
  if (!config::ParseFile(path, &root, error)) return false;
  VehicleConfig c = *out;
  auto fail = [&](const std::string& e) {
    *error = path + ": " + e;
    return false;
  };
  std::string e;
  if (!CheckKnownKeys(root, "",
                      {"vehicle_id", "log_level", "duration_s", "plant", "loop", "command",
                       "limits", "geometry", "sim", "estimator", "climb", "dds_plant",
                       "cmd_vel", "ros"},
                      &e) ||
      !ReadString(root, "", "vehicle_id", &c.vehicle_id, &e) ||
      !ReadString(root, "", "log_level", &c.log_level, &e) ||
      !ReadDouble(root, "", "duration_s", 0, 1e7, &c.duration_s, &e) ||
      !ReadString(root, "", "plant", &c.plant, &e)) {
    return fail(e);
  }
  if (const toml::table* t = root["loop"].as_table()) {
    long long rt = c.realtime_priority;
    long long cpu = c.loop_cpu;
    if (!CheckKnownKeys(*t, "loop",
                        {"rate_hz", "state_rate_hz", "diagnostics_rate_hz", "realtime_priority",
                         "spin_us", "warm_caches", "cpu"},
                        &e) ||
        !ReadDouble(*t, "loop", "spin_us", 0, 5000, &c.spin_us, &e) ||
        !ReadBool(*t, "loop", "warm_caches", &c.warm_caches, &e) ||
        !ReadInt(*t, "loop", "realtime_priority", 0, 99, &rt, &e) ||
        !ReadInt(*t, "loop", "cpu", -1, 1023, &cpu, &e) ||
        !ReadDouble(*t, "loop", "rate_hz", 1, 2000, &c.loop_rate_hz, &e) ||
        !ReadDouble(*t, "loop", "state_rate_hz", 0.1, 2000, &c.state_rate_hz, &e) ||
        !ReadDouble(*t, "loop", "diagnostics_rate_hz", 0.01, 100, &c.diagnostics_rate_hz, &e)) {
      return fail(e);
    }
    c.realtime_priority = static_cast<int>(rt);
    c.loop_cpu = static_cast<int>(cpu);
  }
  if (const toml::table* t = root["command"].as_table()) {
    long long rc_prio = c.control.rover_cmd_priority;
    long long cv_prio = c.control.cmd_vel_priority;
    if (!CheckKnownKeys(*t, "command",
                        {"cmd_timeout_s", "cmd_vel_timeout_s", "max_stamp_age_s",
                         "max_stamp_future_s", "rover_cmd_priority", "cmd_vel_priority",
                         "degraded_limit_scale", "degraded_hold_s", "wheel_accel_limit_radps2",
                         "singular_exit_b", "inverse_b_damping", "estimate_uncertain_enter_deg",
                         "estimate_uncertain_exit_deg", "event_driven"},
                        &e) ||
        !ReadBool(*t, "command", "event_driven", &c.event_driven, &e) ||
        !ReadDouble(*t, "command", "cmd_timeout_s", 0.01, 10, &c.control.cmd_timeout_s, &e) ||
        !ReadDouble(*t, "command", "cmd_vel_timeout_s", 0.01, 10, &c.control.cmd_vel_timeout_s, &e) ||
        !ReadDouble(*t, "command", "max_stamp_age_s", 0.001, 60, &c.control.max_stamp_age_s, &e) ||
        !ReadDouble(*t, "command", "max_stamp_future_s", 0, 60, &c.control.max_stamp_future_s, &e) ||
        !ReadInt(*t, "command", "rover_cmd_priority", 0, 1000, &rc_prio, &e) ||
        !ReadInt(*t, "command", "cmd_vel_priority", 0, 1000, &cv_prio, &e) ||
        !ReadDouble(*t, "command", "degraded_limit_scale", 0, 1, &c.control.degraded_limit_scale, &e) ||
        !ReadDouble(*t, "command", "degraded_hold_s", 0, 10, &c.control.degraded_hold_s, &e) ||
        !ReadDouble(*t, "command", "wheel_accel_limit_radps2", 0.1, 1e4,
                    &c.wheel_shaper.wheel_accel_limit_radps2, &e) ||
        !ReadDouble(*t, "command", "singular_exit_b", 0, 1, &c.wheel_shaper.singular_exit_b, &e) ||
        !ReadDouble(*t, "command", "inverse_b_damping", 0, 1, &c.inverse_b_damping, &e) ||
        !ReadDegrees(*t, "command", "estimate_uncertain_enter_deg", &c.estimate_uncertain_enter_rad, &e) ||
        !ReadDegrees(*t, "command", "estimate_uncertain_exit_deg", &c.estimate_uncertain_exit_rad, &e)) {
      return fail(e);
    }
    c.control.rover_cmd_priority = static_cast<int>(rc_prio);
    c.control.cmd_vel_priority = static_cast<int>(cv_prio);
  }
  if (const toml::table* t = root["limits"].as_table()) {
    if (!LoadLimits(*t, &c.control.limits, &e)) return fail(e);
  }
  if (const toml::table* t = root["geometry"].as_table()) {
    if (!model::LoadGeometryFromToml(*t, &c.geometry, &e)) return fail(e);
  }
  if (const toml::table* t = root["sim"].as_table()) {
    long long seed = c.sim.seed;
    if (!CheckKnownKeys(*t, "sim", {"course", "seed", "sensor_noise", "joint_encoders",
                                    "start_x_m", "rate_hz"}, &e) ||
        !ReadString(*t, "sim", "course", &c.sim.course, &e) ||
        !ReadInt(*t, "sim", "seed", 0, 4294967295LL, &seed, &e) ||
        !ReadBool(*t, "sim", "sensor_noise", &c.sim.sensor_noise, &e) ||
        !ReadBool(*t, "sim", "joint_encoders", &c.sim.joint_encoders, &e) ||
        !ReadDouble(*t, "sim", "start_x_m", -1e4, 1e4, &c.sim.start_x_m, &e) ||
        !ReadDouble(*t, "sim", "rate_hz", 1, 10000, &c.sim.rate_hz, &e)) {
      return fail(e);
    }
    c.sim.seed = static_cast<uint32_t>(seed);
  }
  if (const toml::table* t = root["estimator"].as_table()) {
    if (!CheckKnownKeys(*t, "estimator",
                        {"use_joint_encoders", "gamma_common_sigma_mps",
                         "gamma_level_time_constant_s"},
                        &e) ||
        !ReadBool(*t, "estimator", "use_joint_encoders", &c.estimator_use_joint_encoders, &e) ||
        !ReadDouble(*t, "estimator", "gamma_common_sigma_mps", 1e-6, 10,
                    &c.estimator_gamma_common_sigma_mps, &e) ||
        !ReadDouble(*t, "estimator", "gamma_level_time_constant_s", 1e-3, 1e9,
                    &c.estimator_gamma_level_time_constant_s, &e)) {
      return fail(e);
    }
  }
  if (const toml::table* t = root["climb"].as_table()) {
    if (!CheckKnownKeys(*t, "climb", {"step_height_m"}, &e) ||
        !ReadDouble(*t, "climb", "step_height_m", 0, 5, &c.climb_step_height_m, &e)) {
      return fail(e);
    }
  }
  if (const toml::table* t = root["dds_plant"].as_table()) {
    if (!CheckKnownKeys(*t, "dds_plant", {"sensor_timeout_s"}, &e) ||
        !ReadDouble(*t, "dds_plant", "sensor_timeout_s", 0.001, 10, &c.sensor_timeout_s, &e)) {
      return fail(e);
    }
  }
  if (const toml::table* t = root["cmd_vel"].as_table()) {
    if (!CheckKnownKeys(*t, "cmd_vel", {"stamped"}, &e) ||
        !ReadBool(*t, "cmd_vel", "stamped", &c.cmd_vel_stamped, &e)) {
      return fail(e);
    }
  }
  if (const toml::table* t = root["ros"].as_table()) {
    if (!CheckKnownKeys(*t, "ros",
                        {"enabled", "odom_frame", "base_frame", "frame_prefix", "robot_name"}, &e) ||
        !ReadBool(*t, "ros", "enabled", &c.ros.enabled, &e) ||
        !ReadString(*t, "ros", "odom_frame", &c.ros.odom_frame, &e) ||
        !ReadString(*t, "ros", "base_frame", &c.ros.base_frame, &e) ||
        !ReadString(*t, "ros", "frame_prefix", &c.ros.frame_prefix, &e) ||
        !ReadString(*t, "ros", "robot_name", &c.ros.robot_name, &e)) {
      return fail(e);
    }
  }
  c.control.vehicle_id = c.vehicle_id;
  *out = std::move(c);
  return true;
}

bool ValidateVehicleConfig(const VehicleConfig& c, std::string* error) {
  if (c.vehicle_id.empty()) {
    *error = "vehicle_id must not be empty";
    return false;
  }
  if (c.plant != "sim" && c.plant != "dds") {
    *error = "plant must be 'sim' or 'dds', got '" + c.plant + "'";
    return false;
  }
  if (c.state_rate_hz > c.loop_rate_hz) {
    *error = fmt::format("loop.state_rate_hz ({}) must not exceed loop.rate_hz ({})",
                         c.state_rate_hz, c.loop_rate_hz);
    return false;
  }
  if (c.sim.rate_hz < c.loop_rate_hz) {
    *error = fmt::format("sim.rate_hz ({}) must be at least loop.rate_hz ({})", c.sim.rate_hz,
                         c.loop_rate_hz);
    return false;
  }
  if (c.ros.odom_frame.empty() || c.ros.base_frame.empty() || c.ros.robot_name.empty() ||
      c.ros.odom_frame == c.ros.frame_prefix + c.ros.base_frame) {
    *error = "ros.odom_frame, ros.base_frame and ros.robot_name must be non-empty, and the "
             "odom and base frames distinct";
    return false;
  }
  if (c.control.cmd_timeout_s * c.loop_rate_hz < 2.0) {
    *error = fmt::format("command.cmd_timeout_s ({} s) must span at least two loop periods",
                         c.control.cmd_timeout_s);
    return false;
  }
  return true;
}

}  // namespace rover::vehicle
