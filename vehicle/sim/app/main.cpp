// rover-sim: the built-in simulator as its own process behind the driver contract, as a
// real robot's drivers are: wheel setpoints in on rt/rover/wheel_cmd, sensor frames out
// on rt/rover/sensors, plus its truth (rt/rover/sim/truth) and course
// (rt/rover/sim/terrain). Run the vehicle with --plant dds against it (docs/SIM.md).
//
// Exit codes: 0 clean stop (SIGINT/SIGTERM or --duration), 1 runtime failure,
// 2 usage or configuration error.
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>

#include "rover/common/cli_config.hpp"
#include "rover/common/clock.hpp"
#include "rover/common/log.hpp"
#include "rover/dds/cli.hpp"
#include "sim_config.hpp"
#include "sim_driver.hpp"

namespace {

constexpr const char* kProgram = "rover-sim";

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

struct Options {
  std::string config_file;
  rover::dds::DdsCliOptions dds;
  rover::log::Level log_level{};
};

void AddSimOptions(CLI::App& app, rover::sim_app::SimAppConfig& c, Options& options) {
  app.add_option("--config", options.config_file, "TOML config file (see config/sim.toml)");
  app.add_option("--vehicle-id", c.vehicle_id,
                 "the vehicle whose setpoints it takes (DDS key of its topics)");
  app.add_option("--rate", c.rate_hz, "simulator steps = sensor frames [Hz]")->check(CLI::Range(1.0, 2000.0));
  app.add_option("--setpoint-timeout", c.setpoint_timeout_s,
                 "brake to zero when no enabled setpoint arrived for this long [s]")
      ->check(CLI::Range(0.001, 10.0));
  app.add_option("--duration", c.duration_s, "stop after this long [s] (0 = until a signal)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option(
      "--course", c.course,
      "terrain: built-in name (flat, ramp15, step40, stairs, side, rough, drop15, ramp15down, sidetip) or "
      "a terrain file");
  app.add_option("--seed", c.seed, "seed of the sensor noise and the faults");
  app.add_option("--start-x", c.start_x_m, "start position on the course [m] (default: the course's)");
  app.add_flag("!--no-sensor-noise", c.sensor_noise, "exact sensors (no noise, no bias)");
  app.add_option("--imu", c.imu, "IMU model: datasheet (out of the box) or calibrated (docs/SENSORS.md)")
      ->check(CLI::IsMember({"datasheet", "calibrated"}));
  app.add_flag("!--no-joint-encoders", c.joint_encoders, "no passive-joint encoders (frames say not fitted)");
  app.add_option("--motor-time-constant", c.drivetrain.time_constant_s, "first-order lag of each motor [s]")
      ->check(CLI::Range(0.0, 1.0))
      ->group("Drivetrain");
  app.add_option("--motor-accel-limit", c.drivetrain.accel_limit_radps2,
                 "the motors' own acceleration limit, also braking [rad/s^2]")
      ->check(CLI::PositiveNumber)
      ->group("Drivetrain");
  app.add_option("--log-level", c.log_level, "trace, debug, info, warn, error, off");
}

void AddFaultOptions(CLI::App& app, rover::sim_app::SimAppConfig& c) {
  rover::sim::FrameFaultOptions& f = c.faults;
  const auto add = [&app](const char* name, double& value, const char* help, const CLI::Validator& check) {
    app.add_option(name, value, help)->check(check)->group("Faults");
  };
  const CLI::Range fraction(0.0, 1.0);
  const CLI::Range time(0.0, 1e7);
  add("--fault-jitter-s", f.jitter_s, "publish each frame a random 0..J s late (stamps stay) [s]",
      CLI::Range(0.0, 0.5));
  add("--fault-drop", f.drop_fraction, "share of frames never published", fraction);
  add("--fault-duplicate", f.duplicate_fraction, "share of frames published twice", fraction);
  add("--fault-reorder", f.reorder_fraction, "share of frames swapped with the next", fraction);
  add("--fault-stall-at", f.stall_at_s, "no frames from this time on ... [s]", time);
  add("--fault-stall-for", f.stall_for_s, "... for this long (0 = off) [s]", time);
  app.add_option("--fault-stuck-encoder", f.stuck_encoder_wheel,
                 "WHEEL 0..5 (wheel order): its encoder freezes (-1 = off)")
      ->check(CLI::Range(-1, 5))
      ->group("Faults");
  add("--fault-stuck-at", f.stuck_encoder_at_s, "... from this time on [s]", time);
  app.add_option("--fault-invalid-imu", c.invalid_imu, "body, front or rear: that IMU invalid (none = off)")
      ->check(CLI::IsMember({"none", "body", "front", "rear"}))
      ->group("Faults");
  add("--fault-invalid-imu-at", f.invalid_imu_at_s, "... from this time on ... [s]", time);
  add("--fault-invalid-imu-for", f.invalid_imu_for_s, "... for this long (0 = off) [s]", time);
  app.add_flag("--fault-imu-nan", f.imu_nan, "... valid, but NaN values instead of valid = false")
      ->group("Faults");
  add("--fault-clock-step-at", f.clock_step_at_s, "from this time on ... [s]", time);
  add("--fault-clock-step-s", f.clock_step_s, "... every stamp is this much later (negative: earlier) [s]",
      CLI::Range(-1e6, 1e6));
}

// The config file first, then the flags over it, then the checks across them. -1 to
// go on, else the exit code (0 after --help, 2 for a usage or configuration error).
int ParseCommandLine(int argc, char** argv, rover::sim_app::SimAppConfig& config, Options& options) {
  if (const auto code = rover::cli::LoadConfigFile(
          kProgram, argc, argv, &options.config_file,
          [&](const std::string& path) { return rover::sim_app::LoadSimConfigFile(path, &config); }))
    return *code;
  CLI::App app{
      "rover-sim: the built-in simulator as its own process behind the driver contract.\n"
      "Takes wheel setpoints on rt/rover/wheel_cmd (its vehicle id only; brakes to zero when they\n"
      "stop or say disable), turns the wheels through a motor model and publishes one sensor frame\n"
      "per step on rt/rover/sensors, the truth of each on rt/rover/sim/truth and the course on\n"
      "rt/rover/sim/terrain. Faults make it a misbehaving driver. Times of faults are seconds\n"
      "since the start.",
      kProgram};
  AddSimOptions(app, config, options);
  AddFaultOptions(app, config);
  rover::dds::AddDdsOptions(app, &options.dds);
  if (const int code = rover::dds::ParseCommandLine(app, argc, argv); code >= 0) return code;
  if (const auto code = rover::cli::ParseLogLevel(kProgram, config.log_level, &options.log_level))
    return *code;
  if (const rover::Status status = rover::sim_app::FinishSimConfig(&config); !status.ok()) {
    std::fprintf(stderr, "%s: %s\n", kProgram, status.message().c_str());
    return rover::cli::ExitCodeFor(status);
  }
  return -1;
}

int Run(const rover::sim_app::SimAppConfig& config, rover::sim::TerrainCourse course,
        const Options& options) {
  const auto& clock = rover::SystemClock::Instance();
  auto participant = rover::dds::Participant::Create(
      rover::dds::ToParticipantOptions(options.dds, std::string(kProgram) + "/" + config.vehicle_id));
  if (!participant.ok()) {
    ROVER_LOG_ERROR("DDS: {}", participant.status().message());
    return rover::cli::kExitRuntime;
  }
  const rover::dds::CredentialsWatch credentials((*participant)->credentials());
  auto driver = rover::sim_app::SimDriver::Create(**participant, config, std::move(course), clock);
  if (!driver.ok()) {
    ROVER_LOG_ERROR("DDS: {}", driver.status().message());
    return rover::cli::kExitRuntime;
  }
  ROVER_LOG_INFO(
      "rover-sim '{}' up: domain {}, course {}, {} Hz, seed {}, setpoint timeout {} s, motors {} s lag, "
      "{} rad/s^2",
      config.vehicle_id, (*participant)->domain_id(), config.course, config.rate_hz, config.seed,
      config.setpoint_timeout_s, config.drivetrain.time_constant_s, config.drivetrain.accel_limit_radps2);
  (*driver)->Run(g_stop);
  (*driver)->LogSummary();
  return credentials.expired() ? rover::cli::kExitRuntime : rover::cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  rover::sim_app::SimAppConfig config;
  Options options;
  if (const int code = ParseCommandLine(argc, argv, config, options); code >= 0) return code;
  // A course that does not load is the user's error, before any DDS exists.
  auto course = rover::sim_app::LoadCourse(config.course);
  if (!course.ok()) {
    std::fprintf(stderr, "%s: %s\n", kProgram, course.status().message().c_str());
    return rover::cli::ExitCodeFor(course.status());
  }
  rover::log::Init(kProgram, options.log_level);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    return Run(config, std::move(course).value(), options);
  } catch (const std::exception& e) {
    ROVER_LOG_ERROR("fatal: {}", e.what());
    return rover::cli::kExitRuntime;
  }
}
