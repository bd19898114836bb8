#include "rover/vehicle/config.hpp"

#include <filesystem>

#include "rover/common/format.hpp"
#include "rover/common/toml_config.hpp"
#include "rover/model/config.hpp"
#include "rover/common/units.hpp"

namespace rover::vehicle {
namespace {
using config::CheckKnownKeys;
using config::ReadBool;
using config::ReadDouble;
using config::ReadInt;
using config::ReadString;

Status LoadLimits(const toml::table& t, control::TwistLimits* limits) {
  ROVER_RETURN_IF_ERROR(CheckKnownKeys(t, "limits", {"wx", "wy", "wz", "vx", "vy", "vz"}));
  for (std::size_t i = 0; i < 6; ++i) {
    const char* axis = model::kTwistAxisNames[i];
    const toml::table* a = t[axis].as_table();
    if (a == nullptr) {
      if (t.contains(axis)) {
        return Status(
            StatusCode::kInvalidArgument,
            fmt::format("limits.{}: expected a table {{ max = .., accel = .., decel = .. }}", axis));
      }
      continue;
    }
    const std::string prefix = fmt::format("limits.{}", axis);
    auto& lim = limits->axes[i];
    ROVER_RETURN_IF_ERROR(FirstError({CheckKnownKeys(*a, prefix, {"max", "accel", "decel", "stop_decel"}),
                                      ReadDouble(*a, prefix, "max", 0, 10, &lim.max_abs),
                                      ReadDouble(*a, prefix, "accel", 0, 1000, &lim.max_accel),
                                      ReadDouble(*a, prefix, "decel", 0, 1000, &lim.max_decel),
                                      ReadDouble(*a, prefix, "stop_decel", 0, 1000, &lim.stop_decel)}));
  }
  return Status::Ok();
}

// An angle given in degrees (0..180) into radians.
Status ReadDegrees(const toml::table& t, const char* table, const char* key, double* rad) {
  double deg = RadToDeg(*rad);
  ROVER_RETURN_IF_ERROR(ReadDouble(t, table, key, 0, 180, &deg));
  *rad = DegToRad(deg);
  return Status::Ok();
}

// One loader per table of vehicle.toml (config/vehicle.toml documents every key); each
// fills the scratch copy only.
Status LoadLoop(const toml::table& t, VehicleConfig* c) {
  long long rt = c->realtime_priority;
  long long cpu = c->loop_cpu;
  ROVER_RETURN_IF_ERROR(FirstError(
      {CheckKnownKeys(t, "loop",
                      {"rate_hz", "state_rate_hz", "decimated_state_rate_hz", "diagnostics_rate_hz",
                       "realtime_priority", "spin_us", "warm_caches", "cpu"}),
       ReadDouble(t, "loop", "spin_us", 0, 5000, &c->spin_us),
       ReadBool(t, "loop", "warm_caches", &c->warm_caches),
       ReadInt(t, "loop", "realtime_priority", 0, 99, &rt), ReadInt(t, "loop", "cpu", -1, 1023, &cpu),
       ReadDouble(t, "loop", "rate_hz", 1, 2000, &c->loop_rate_hz),
       ReadDouble(t, "loop", "state_rate_hz", 0.1, 2000, &c->state_rate_hz),
       ReadDouble(t, "loop", "decimated_state_rate_hz", 0, 2000, &c->decimated_state_rate_hz),
       ReadDouble(t, "loop", "diagnostics_rate_hz", 0.01, 100, &c->diagnostics_rate_hz)}));
  c->realtime_priority = static_cast<int>(rt);
  c->loop_cpu = static_cast<int>(cpu);
  return Status::Ok();
}

Status LoadCommand(const toml::table& t, VehicleConfig* c) {
  long long rc_prio = c->control.rover_cmd_priority;
  long long cv_prio = c->control.cmd_vel_priority;
  ROVER_RETURN_IF_ERROR(FirstError(
      {CheckKnownKeys(t, "command",
                      {"cmd_timeout_s", "cmd_vel_timeout_s", "max_stamp_age_s", "max_stamp_future_s",
                       "rover_cmd_priority", "cmd_vel_priority", "degraded_limit_scale", "degraded_hold_s",
                       "wheel_accel_limit_radps2", "singular_exit_b", "inverse_b_damping",
                       "estimate_uncertain_enter_deg", "estimate_uncertain_exit_deg",
                       "estimate_uncertain_limit_scale", "event_driven"}),
       ReadBool(t, "command", "event_driven", &c->event_driven),
       ReadDouble(t, "command", "cmd_timeout_s", 0.01, 10, &c->control.cmd_timeout_s),
       ReadDouble(t, "command", "cmd_vel_timeout_s", 0.01, 10, &c->control.cmd_vel_timeout_s),
       ReadDouble(t, "command", "max_stamp_age_s", 0.001, 60, &c->control.max_stamp_age_s),
       ReadDouble(t, "command", "max_stamp_future_s", 0, 60, &c->control.max_stamp_future_s),
       ReadInt(t, "command", "rover_cmd_priority", 0, 1000, &rc_prio),
       ReadInt(t, "command", "cmd_vel_priority", 0, 1000, &cv_prio),
       ReadDouble(t, "command", "degraded_limit_scale", 0, 1, &c->control.degraded_limit_scale),
       ReadDouble(t, "command", "degraded_hold_s", 0, 10, &c->control.degraded_hold_s),
       ReadDouble(t, "command", "estimate_uncertain_limit_scale", 0, 1, &c->control.uncertain_limit_scale),
       ReadDouble(t, "command", "wheel_accel_limit_radps2", 0.1, 1e4,
                  &c->wheel_shaper.wheel_accel_limit_radps2),
       ReadDouble(t, "command", "singular_exit_b", 0, 1, &c->wheel_shaper.singular_exit_b),
       ReadDouble(t, "command", "inverse_b_damping", 0, 1, &c->inverse_b_damping),
       ReadDegrees(t, "command", "estimate_uncertain_enter_deg", &c->estimate_uncertain_enter_rad),
       ReadDegrees(t, "command", "estimate_uncertain_exit_deg", &c->estimate_uncertain_exit_rad)}));
  c->control.rover_cmd_priority = static_cast<int>(rc_prio);
  c->control.cmd_vel_priority = static_cast<int>(cv_prio);
  return Status::Ok();
}

Status LoadLimitsTable(const toml::table& t, VehicleConfig* c) { return LoadLimits(t, &c->control.limits); }

Status LoadGeometry(const toml::table& t, VehicleConfig* c) {
  return model::LoadGeometryFromToml(t, &c->geometry);
}

Status LoadSim(const toml::table& t, VehicleConfig* c) {
  long long seed = c->sim.seed;
  ROVER_RETURN_IF_ERROR(FirstError(
      {CheckKnownKeys(t, "sim",
                      {"course", "seed", "sensor_noise", "imu", "joint_encoders", "start_x_m", "rate_hz",
                       "motor_time_constant_s", "motor_accel_limit_radps2"}),
       ReadString(t, "sim", "imu", &c->sim.imu), ReadString(t, "sim", "course", &c->sim.course),
       ReadInt(t, "sim", "seed", 0, 4294967295LL, &seed),
       ReadBool(t, "sim", "sensor_noise", &c->sim.sensor_noise),
       ReadBool(t, "sim", "joint_encoders", &c->sim.joint_encoders),
       ReadDouble(t, "sim", "start_x_m", -1e4, 1e4, &c->sim.start_x_m),
       ReadDouble(t, "sim", "rate_hz", 1, 10000, &c->sim.rate_hz),
       ReadDouble(t, "sim", "motor_time_constant_s", 0, 1, &c->sim.motor_time_constant_s),
       ReadDouble(t, "sim", "motor_accel_limit_radps2", 1e-3, 1e6, &c->sim.motor_accel_limit_radps2)}));
  c->sim.seed = static_cast<uint32_t>(seed);
  if (c->sim.imu != "datasheet" && c->sim.imu != "calibrated") {
    return Status(StatusCode::kInvalidArgument,
                  fmt::format("sim.imu: expected \"datasheet\" or \"calibrated\", got \"{}\"", c->sim.imu));
  }
  return Status::Ok();
}

Status LoadEstimator(const toml::table& t, VehicleConfig* c) {
  return FirstError(
      {CheckKnownKeys(t, "estimator",
                      {"use_joint_encoders", "gamma_common_sigma_mps", "gamma_level_time_constant_s"}),
       ReadBool(t, "estimator", "use_joint_encoders", &c->estimator_use_joint_encoders),
       ReadDouble(t, "estimator", "gamma_common_sigma_mps", 1e-6, 10, &c->estimator_gamma_common_sigma_mps),
       ReadDouble(t, "estimator", "gamma_level_time_constant_s", 1e-3, 1e9,
                  &c->estimator_gamma_level_time_constant_s)});
}

Status LoadImu(const toml::table& t, VehicleConfig* c) { return LoadImuTable(t, &c->imu); }

Status LoadClimb(const toml::table& t, VehicleConfig* c) {
  return FirstError({CheckKnownKeys(t, "climb", {"step_height_m"}),
                     ReadDouble(t, "climb", "step_height_m", 0, 5, &c->climb_step_height_m)});
}

Status LoadDdsPlant(const toml::table& t, VehicleConfig* c) {
  return FirstError({CheckKnownKeys(t, "dds_plant", {"sensor_timeout_s", "frame_rate_hz"}),
                     ReadDouble(t, "dds_plant", "sensor_timeout_s", 0.001, 10, &c->sensor_timeout_s),
                     ReadDouble(t, "dds_plant", "frame_rate_hz", 1, 10000, &c->frame_rate_hz)});
}

Status LoadCmdVel(const toml::table& t, VehicleConfig* c) {
  return FirstError(
      {CheckKnownKeys(t, "cmd_vel", {"stamped"}), ReadBool(t, "cmd_vel", "stamped", &c->cmd_vel_stamped)});
}

Status LoadRos(const toml::table& t, VehicleConfig* c) {
  return FirstError(
      {CheckKnownKeys(t, "ros", {"enabled", "odom_frame", "base_frame", "frame_prefix", "robot_name"}),
       ReadBool(t, "ros", "enabled", &c->ros.enabled), ReadString(t, "ros", "odom_frame", &c->ros.odom_frame),
       ReadString(t, "ros", "base_frame", &c->ros.base_frame),
       ReadString(t, "ros", "frame_prefix", &c->ros.frame_prefix),
       ReadString(t, "ros", "robot_name", &c->ros.robot_name)});
}

Status LoadAssist(const toml::table& t, VehicleConfig* c) {
  AssistConfig& a = c->assist;
  return FirstError({CheckKnownKeys(t, "assist",
                                    {"prediction_rate_hz", "stability_warn", "stability_critical",
                                     "speed_assist", "stop_margin_m"}),
                     ReadDouble(t, "assist", "prediction_rate_hz", 0, 50, &a.prediction_rate_hz),
                     ReadBool(t, "assist", "speed_assist", &a.speed_assist),
                     ReadDouble(t, "assist", "stop_margin_m", 0, 2, &a.stop_margin_m),
                     ReadDouble(t, "assist", "stability_warn", 0, 1, &a.stability_warn),
                     ReadDouble(t, "assist", "stability_critical", 0, 1, &a.stability_critical)});
}

// The tables of vehicle.toml, in the order they are read.
struct Section {
  const char* name;
  Status (*load)(const toml::table&, VehicleConfig*);
};
constexpr Section kSections[] = {
    {"loop", LoadLoop},         {"command", LoadCommand}, {"limits", LoadLimitsTable},
    {"geometry", LoadGeometry}, {"sim", LoadSim},         {"estimator", LoadEstimator},
    {"imu", LoadImu},           {"climb", LoadClimb},     {"dds_plant", LoadDdsPlant},
    {"cmd_vel", LoadCmdVel},    {"ros", LoadRos},         {"assist", LoadAssist},
};

}  // namespace

Status LoadVehicleConfigFile(const std::string& path, VehicleConfig* out) {
  auto parsed = config::ParseFile(path);
  if (!parsed.ok()) return parsed.status();
  const toml::table& root = *parsed;
  VehicleConfig c = *out;
  ROVER_RETURN_IF_ERROR(
      Annotate(FirstError({CheckKnownKeys(root, "",
                                          {"vehicle_id", "log_level", "duration_s", "plant", "loop",
                                           "command", "limits", "geometry", "sim", "estimator", "imu",
                                           "climb", "dds_plant", "cmd_vel", "ros", "assist"}),
                           ReadString(root, "", "vehicle_id", &c.vehicle_id),
                           ReadString(root, "", "log_level", &c.log_level),
                           ReadDouble(root, "", "duration_s", 0, 1e7, &c.duration_s),
                           ReadString(root, "", "plant", &c.plant)}),
               path));
  for (const Section& section : kSections) {
    if (const toml::table* t = root[section.name].as_table()) {
      ROVER_RETURN_IF_ERROR(Annotate(section.load(*t, &c), path));
    }
  }
  // A file the config names sits beside the config, wherever the process runs from
  // (the calibration file travels with the config into a container).
  const std::filesystem::path named = c.imu.calibration_file;
  if (root["imu"]["calibration_file"] && !named.empty() && named.is_relative()) {
    c.imu.calibration_file = (std::filesystem::path(path).parent_path() / named).string();
  }
  c.control.vehicle_id = c.vehicle_id;
  *out = std::move(c);
  return Status::Ok();
}

Status LoadReferencedFiles(VehicleConfig* config) {
  if (config->imu.calibration_file.empty()) return Status::Ok();
  return Annotate(LoadImuCalibrationFile(config->imu.calibration_file, &config->imu.calibration),
                  "imu.calibration_file");
}

Status ValidateVehicleConfig(const VehicleConfig& c) {
  if (c.vehicle_id.empty()) {
    return Status(StatusCode::kInvalidArgument, "vehicle_id must not be empty");
  }
  // A plant is a name the registry resolves at start-up (built in, or a plant module);
  // here only its form: it names a module file, so no path separators.
  if (c.plant.empty() || c.plant.find_first_of("/\\. ") != std::string::npos) {
    return Status(StatusCode::kInvalidArgument,
                  "plant must be a plant name such as 'sim' or 'dds', got '" + c.plant + "'");
  }
  if (c.state_rate_hz > c.loop_rate_hz) {
    return Status(StatusCode::kInvalidArgument,
                  fmt::format("loop.state_rate_hz ({}) must not exceed loop.rate_hz ({})", c.state_rate_hz,
                              c.loop_rate_hz));
  }
  if (c.decimated_state_rate_hz > c.state_rate_hz) {
    return Status(StatusCode::kInvalidArgument,
                  fmt::format("loop.decimated_state_rate_hz ({}) must not exceed loop.state_rate_hz ({})",
                              c.decimated_state_rate_hz, c.state_rate_hz));
  }
  if (c.assist.speed_assist && c.assist.prediction_rate_hz <= 0.0) {
    return Status(StatusCode::kInvalidArgument,
                  "assist.speed_assist needs the prediction: assist.prediction_rate_hz must be above 0");
  }
  if (c.assist.stability_critical > c.assist.stability_warn) {
    return Status(StatusCode::kInvalidArgument,
                  fmt::format("assist.stability_critical ({}) must not exceed assist.stability_warn ({})",
                              c.assist.stability_critical, c.assist.stability_warn));
  }
  if (c.sim.rate_hz < c.loop_rate_hz) {
    return Status(
        StatusCode::kInvalidArgument,
        fmt::format("sim.rate_hz ({}) must be at least loop.rate_hz ({})", c.sim.rate_hz, c.loop_rate_hz));
  }
  if (c.ros.odom_frame.empty() || c.ros.base_frame.empty() || c.ros.robot_name.empty() ||
      c.ros.odom_frame == c.ros.frame_prefix + c.ros.base_frame) {
    return Status(StatusCode::kInvalidArgument,
                  "ros.odom_frame, ros.base_frame and ros.robot_name must be non-empty, and the "
                  "odom and base frames distinct");
  }
  if (c.control.cmd_timeout_s * c.loop_rate_hz < 2.0) {
    return Status(StatusCode::kInvalidArgument,
                  fmt::format("command.cmd_timeout_s ({} s) must span at least two loop periods",
                              c.control.cmd_timeout_s));
  }
  return Status::Ok();
}

}  // namespace rover::vehicle
