#include "sim_config.hpp"

#include <cmath>

#include "rover/common/format.hpp"
#include "rover/common/toml_config.hpp"
#include "rover/model/config.hpp"

namespace rover::sim_app {
namespace {

using config::CheckKnownKeys;
using config::ReadBool;
using config::ReadDouble;
using config::ReadInt;
using config::ReadNonNegative;
using config::ReadPositive;
using config::ReadString;

Status LoadDriver(const toml::table& t, SimAppConfig* c) {
  return FirstError({CheckKnownKeys(t, "driver", {"rate_hz", "setpoint_timeout_s"}),
                     ReadDouble(t, "driver", "rate_hz", 1, 2000, &c->rate_hz),
                     ReadDouble(t, "driver", "setpoint_timeout_s", 0.001, 10, &c->setpoint_timeout_s)});
}

Status LoadSim(const toml::table& t, SimAppConfig* c) {
  long long seed = c->seed;
  long long unit_seed = c->imu_unit_seed;
  ROVER_RETURN_IF_ERROR(FirstError(
      {CheckKnownKeys(
           t, "sim",
           {"course", "seed", "start_x_m", "sensor_noise", "imu", "imu_unit_seed", "joint_encoders"}),
       ReadString(t, "sim", "imu", &c->imu), ReadInt(t, "sim", "imu_unit_seed", 0, 4294967295LL, &unit_seed),
       ReadString(t, "sim", "course", &c->course), ReadInt(t, "sim", "seed", 0, 4294967295LL, &seed),
       ReadDouble(t, "sim", "start_x_m", -1e4, 1e4, &c->start_x_m),
       ReadBool(t, "sim", "sensor_noise", &c->sensor_noise),
       ReadBool(t, "sim", "joint_encoders", &c->joint_encoders)}));
  c->seed = static_cast<uint32_t>(seed);
  c->imu_unit_seed = static_cast<uint32_t>(unit_seed);
  if (c->imu != "datasheet" && c->imu != "calibrated") {
    return Status(StatusCode::kInvalidArgument,
                  fmt::format("sim.imu: expected \"datasheet\" or \"calibrated\", got \"{}\"", c->imu));
  }
  return Status::Ok();
}

Status LoadDrivetrain(const toml::table& t, SimAppConfig* c) {
  return FirstError({CheckKnownKeys(t, "drivetrain", {"time_constant_s", "accel_limit_radps2"}),
                     ReadDouble(t, "drivetrain", "time_constant_s", 0, 1, &c->drivetrain.time_constant_s),
                     ReadPositive(t, "drivetrain", "accel_limit_radps2", &c->drivetrain.accel_limit_radps2)});
}

Status LoadFaults(const toml::table& t, SimAppConfig* c) {
  sim::FrameFaultOptions& f = c->faults;
  long long wheel = f.stuck_encoder_wheel;
  ROVER_RETURN_IF_ERROR(
      FirstError({CheckKnownKeys(t, "faults",
                                 {"jitter_s", "drop_fraction", "duplicate_fraction", "reorder_fraction",
                                  "stall_at_s", "stall_for_s", "stuck_encoder_wheel", "stuck_encoder_at_s",
                                  "invalid_imu", "invalid_imu_at_s", "invalid_imu_for_s", "imu_nan",
                                  "clock_step_at_s", "clock_step_s"}),
                  ReadDouble(t, "faults", "jitter_s", 0, 0.5, &f.jitter_s),
                  ReadDouble(t, "faults", "drop_fraction", 0, 1, &f.drop_fraction),
                  ReadDouble(t, "faults", "duplicate_fraction", 0, 1, &f.duplicate_fraction),
                  ReadDouble(t, "faults", "reorder_fraction", 0, 1, &f.reorder_fraction),
                  ReadNonNegative(t, "faults", "stall_at_s", &f.stall_at_s),
                  ReadNonNegative(t, "faults", "stall_for_s", &f.stall_for_s),
                  ReadInt(t, "faults", "stuck_encoder_wheel", -1, 5, &wheel),
                  ReadNonNegative(t, "faults", "stuck_encoder_at_s", &f.stuck_encoder_at_s),
                  ReadString(t, "faults", "invalid_imu", &c->invalid_imu),
                  ReadNonNegative(t, "faults", "invalid_imu_at_s", &f.invalid_imu_at_s),
                  ReadNonNegative(t, "faults", "invalid_imu_for_s", &f.invalid_imu_for_s),
                  ReadBool(t, "faults", "imu_nan", &f.imu_nan),
                  ReadNonNegative(t, "faults", "clock_step_at_s", &f.clock_step_at_s),
                  ReadDouble(t, "faults", "clock_step_s", -1e6, 1e6, &f.clock_step_s)}));
  f.stuck_encoder_wheel = static_cast<int>(wheel);
  return Status::Ok();
}

Status LoadGeometry(const toml::table& t, SimAppConfig* c) {
  return model::LoadGeometryFromToml(t, &c->geometry);
}

struct Section {
  const char* name;
  Status (*load)(const toml::table&, SimAppConfig*);
};
constexpr Section kSections[] = {
    {"driver", LoadDriver}, {"sim", LoadSim},           {"drivetrain", LoadDrivetrain},
    {"faults", LoadFaults}, {"geometry", LoadGeometry},
};

Status Invalid(const std::string& message) { return Status(StatusCode::kInvalidArgument, message); }

// What a flag can set outside the ranges the loader checks.
Status CheckRanges(const SimAppConfig& c) {
  const sim::FrameFaultOptions& f = c.faults;
  const auto fraction = [](double v) { return v >= 0.0 && v <= 1.0; };
  const auto duration = [](double v) { return v >= 0.0 && std::isfinite(v); };
  if (c.vehicle_id.empty()) return Invalid("vehicle_id must not be empty");
  if (!(c.rate_hz >= 1.0 && c.rate_hz <= 2000.0))
    return Invalid(fmt::format("driver.rate_hz: must be in [1, 2000], got {}", c.rate_hz));
  if (!(c.setpoint_timeout_s >= 0.001 && c.setpoint_timeout_s <= 10.0))
    return Invalid(
        fmt::format("driver.setpoint_timeout_s: must be in [0.001, 10], got {}", c.setpoint_timeout_s));
  if (!(c.duration_s >= 0.0 && c.duration_s <= 1e7))
    return Invalid(fmt::format("duration_s: must be in [0, 1e7], got {}", c.duration_s));
  if (!(c.drivetrain.time_constant_s >= 0.0 && c.drivetrain.time_constant_s <= 1.0))
    return Invalid(
        fmt::format("drivetrain.time_constant_s: must be in [0, 1], got {}", c.drivetrain.time_constant_s));
  if (!(c.drivetrain.accel_limit_radps2 > 0.0 && std::isfinite(c.drivetrain.accel_limit_radps2)))
    return Invalid(fmt::format("drivetrain.accel_limit_radps2: must be finite and > 0, got {}",
                               c.drivetrain.accel_limit_radps2));
  if (!(f.jitter_s >= 0.0 && f.jitter_s <= 0.5))
    return Invalid(fmt::format("faults.jitter_s: must be in [0, 0.5], got {}", f.jitter_s));
  if (!fraction(f.drop_fraction) || !fraction(f.duplicate_fraction) || !fraction(f.reorder_fraction))
    return Invalid("faults.drop_fraction, duplicate_fraction, reorder_fraction: must be in [0, 1]");
  if (!duration(f.stall_at_s) || !duration(f.stall_for_s) || !duration(f.stuck_encoder_at_s) ||
      !duration(f.invalid_imu_at_s) || !duration(f.invalid_imu_for_s) || !duration(f.clock_step_at_s))
    return Invalid("faults: every *_at_s and *_for_s must be finite and >= 0");
  if (!std::isfinite(f.clock_step_s) || std::abs(f.clock_step_s) > 1e6)
    return Invalid(fmt::format("faults.clock_step_s: must be in [-1e6, 1e6], got {}", f.clock_step_s));
  if (f.stuck_encoder_wheel < -1 || f.stuck_encoder_wheel > 5)
    return Invalid(
        fmt::format("faults.stuck_encoder_wheel: must be -1 (off) or 0..5, got {}", f.stuck_encoder_wheel));
  return Status::Ok();
}

}  // namespace

Status LoadSimConfigFile(const std::string& path, SimAppConfig* out) {
  auto parsed = config::ParseFile(path);
  if (!parsed.ok()) return parsed.status();
  const toml::table& root = *parsed;
  SimAppConfig c = *out;
  ROVER_RETURN_IF_ERROR(
      Annotate(FirstError({CheckKnownKeys(root, "",
                                          {"vehicle_id", "log_level", "duration_s", "driver", "sim",
                                           "drivetrain", "faults", "geometry"}),
                           ReadString(root, "", "vehicle_id", &c.vehicle_id),
                           ReadString(root, "", "log_level", &c.log_level),
                           ReadDouble(root, "", "duration_s", 0, 1e7, &c.duration_s)}),
               path));
  for (const Section& section : kSections) {
    if (const toml::node* node = root.get(section.name)) {
      const toml::table* t = node->as_table();
      if (t == nullptr) return Invalid(fmt::format("{}: {}: must be a table", path, section.name));
      ROVER_RETURN_IF_ERROR(Annotate(section.load(*t, &c), path));
    }
  }
  *out = std::move(c);
  return Status::Ok();
}

Status FinishSimConfig(SimAppConfig* c) {
  ROVER_RETURN_IF_ERROR(CheckRanges(*c));
  if (c->invalid_imu == "none") {
    c->faults.invalid_imu = sim::ImuChoice::kNone;
  } else if (c->invalid_imu == "body") {
    c->faults.invalid_imu = sim::ImuChoice::kBody;
  } else if (c->invalid_imu == "front") {
    c->faults.invalid_imu = sim::ImuChoice::kFront;
  } else if (c->invalid_imu == "rear") {
    c->faults.invalid_imu = sim::ImuChoice::kRear;
  } else {
    return Invalid("faults.invalid_imu: must be none, body, front or rear, got '" + c->invalid_imu + "'");
  }
  c->faults.seed = c->seed;
  c->drivetrain.rate_limit_radps = c->geometry.wheel_rate_limit_radps;
  return Status::Ok();
}

Result<sim::TerrainCourse> LoadCourse(const std::string& course) {
  auto loaded = sim::BuiltinCourse(course);
  if (loaded.ok()) return loaded;
  loaded = sim::LoadTerrainFile(course);
  if (loaded.ok()) return loaded;
  if (loaded.status().code() == StatusCode::kNotFound) {
    return Status(StatusCode::kNotFound,
                  fmt::format("terrain: '{}' is neither a built-in course ({}) nor a readable terrain file",
                              course, fmt::join(sim::BuiltinCourseNames(), ", ")));
  }
  // kParseError: a malformed file; its message names the file and line.
  return Annotate(loaded.status(), "terrain");
}

}  // namespace rover::sim_app
