// rover-vehicle: the vehicle process. A fixed-rate control loop that turns operator
// commands into six wheel rates through the kineto-static model, over the built-in
// simulator (default) or real drivers (--plant dds), and publishes its state. Its
// parts (docs/VEHICLE.md): the plant factory, the DDS endpoints, the state publisher,
// the real-time configuration and the control loop with its zero-wheel guard.
//
// Exit codes: 0 clean stop (SIGINT/SIGTERM or --duration), 1 runtime failure,
// 2 usage or configuration error.
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>

#include "calibrate.hpp"
#include "endpoints.hpp"
#include "rover/vehicle/loop.hpp"
#include "plant_factory.hpp"
#include "realtime.hpp"
#include "rover/common/cli_config.hpp"
#include "rover/common/clock.hpp"
#include "rover/common/log.hpp"
#include "rover/common/status.hpp"
#include "rover/dds/cli.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/vehicle/config.hpp"
#include "rover/vehicle/cycle.hpp"
#include "state_publisher.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

struct Options {
  std::string config_file;
  std::string estimator = "estimator";  // or "truth" (simulator only)
  rover::dds::DdsCliOptions dds;
  rover::log::Level log_level{};               // parsed from config.log_level
  rover::vehicle::CalibrateOptions calibrate;  // --calibrate FILE: the procedure instead of the loop
};

// The command line: a declarative option table.
void AddOptions(CLI::App& app, rover::vehicle::VehicleConfig& config, Options& options) {
  app.add_option("--config", options.config_file, "TOML config file (see config/vehicle.toml)");
  app.add_option("--vehicle-id", config.vehicle_id, "vehicle id (DDS key of every topic)");
  app.add_option("--rate", config.loop_rate_hz, "control loop rate [Hz]")->check(CLI::Range(1.0, 2000.0));
  app.add_option("--rt-priority", config.realtime_priority,
                 "SCHED_FIFO priority of the loop thread (1..99, 0 = off; needs root)")
      ->check(CLI::Range(0, 99));
  app.add_option("--spin-us", config.spin_us,
                 "busy-wait this long before each deadline instead of sleeping [us] (0 = off)")
      ->check(CLI::Range(0.0, 5000.0));
  app.add_option("--cpu", config.loop_cpu, "pin the loop thread to this CPU (-1 = off)")
      ->check(CLI::Range(-1, 1023));
  app.add_flag("--warm-caches,!--no-warm-caches", config.warm_caches,
               "with --spin-us: rehearse the cycle on scratch copies at the start of the spin "
               "window, so the deadline's compute runs on warm caches (default on)");
  app.add_option("--state-rate", config.state_rate_hz, "rt/rover/state rate [Hz]")
      ->check(CLI::Range(0.1, 2000.0));
  app.add_option("--decimated-state-rate", config.decimated_state_rate_hz,
                 "rt/rover/state/decimated rate for slow links [Hz]; 0 = off")
      ->check(CLI::Range(0.0, 2000.0));
  app.add_option("--cmd-timeout", config.control.cmd_timeout_s,
                 "stop when no valid command for this long [s]")
      ->check(CLI::Range(0.01, 10.0));
  app.add_option("--plant", config.plant,
                 "sim (the simulator's plant module) or dds (real drivers over DDS, built in); "
                 "another name loads the plant module rover_plant_NAME.so (docs/VEHICLE.md)");
  app.add_option("--course", config.sim.course,
                 "simulator terrain: built-in name (flat, ramp15, step40, stairs, side, rough, drop15, "
                 "ramp15down, sidetip) "
                 "or a terrain file");
  app.add_option("--seed", config.sim.seed, "simulator seed");
  app.add_option("--start-x", config.sim.start_x_m, "simulator start position on the course [m]");
  app.add_flag("!--no-joint-encoders", config.sim.joint_encoders,
               "simulate no passive-joint encoders (IMU-only estimation)");
  app.add_flag("!--no-sensor-noise", config.sim.sensor_noise, "simulate exact sensors");
  app.add_option("--sim-imu", config.sim.imu,
                 "simulated IMUs: datasheet (out of the box) or calibrated (the kinder model)")
      ->check(CLI::IsMember({"datasheet", "calibrated"}));
  app.add_option("--imu-calibration", config.imu.calibration_file,
                 "the IMU calibration file to load (written by --calibrate)");
  app.add_option("--startup-calibration", config.imu.startup_calibration_s,
                 "at start, stand still this long averaging the gyros before driving [s] (0 = off)")
      ->check(CLI::Range(0.0, 600.0));
  CLI::Option* calibrate =
      app.add_option("--calibrate", options.calibrate.file,
                     "run the calibration procedure instead of driving: wheels braked, keep the rover "
                     "still on a flat floor; writes the IMU offsets to this file (docs/SENSORS.md)");
  app.add_option("--calibrate-s", options.calibrate.duration_s, "with --calibrate: at rest this long [s]")
      ->check(CLI::Range(0.5, 600.0));
  app.add_flag("--calibrate-turn", options.calibrate.turn,
               "with --calibrate: then turn on the spot by half a revolution and average again, "
               "for the accelerometers' horizontal offsets (the rover moves: keep 1.5 m clear)")
      ->needs(calibrate);
  app.add_flag("--calibrate-drive", options.calibrate.drive,
               "with --calibrate: then drive 0.3 m straight forward and back, twice, for each IMU's yaw "
               "alignment (the rover moves: keep 1 m ahead and behind clear)")
      ->needs(calibrate);
  app.add_option("--estimator", options.estimator,
                 "configuration source: estimator (default) or truth (simulator truth)")
      ->check(CLI::IsMember({"estimator", "truth"}));
  app.add_option("--step-height", config.climb_step_height_m,
                 "step height assumed by the published climb margin [m]");
  app.add_option("--prediction-rate", config.assist.prediction_rate_hz,
                 "rt/rover/prediction: the margins over the next 1.5 m, per second (0 = off; docs/ASSIST.md)")
      ->check(CLI::Range(0.0, 50.0));
  app.add_flag("--speed-assist,!--no-speed-assist", config.assist.speed_assist,
               "cap the forward speed where the prediction says the rover must not go (docs/ASSIST.md)");
  app.add_flag("--cmd-vel-stamped,!--no-cmd-vel-stamped", config.cmd_vel_stamped,
               "rt/cmd_vel is a geometry_msgs/msg/TwistStamped (stamp checked against "
               "cmd_vel_timeout_s and max_stamp_future_s) instead of a Twist");
  app.add_flag("--event-driven,!--no-event-driven", config.event_driven,
               "with real drivers (--plant dds), apply an accepted command at once instead of "
               "at the next cycle (default on)");
  app.add_flag("--ros-outputs,!--no-ros-outputs", config.ros.enabled,
               "publish rt/odom, rt/tf, rt/tf_static, rt/joint_states, rt/diagnostics, "
               "rt/robot_description (default on)");
  app.add_option("--duration", config.duration_s, "stop after this long [s] (0 = until a signal)");
  app.add_option("--log-level", config.log_level, "trace, debug, info, warn, error, off");
  rover::dds::AddDdsOptions(app, &options.dds);
}

// The config file first, then the flags over it, then the checks across them. -1 to
// go on, else the exit code (0 after --help, 2 for a usage or configuration error).
int ParseCommandLine(int argc, char** argv, rover::vehicle::VehicleConfig& config, Options& options) {
  // Pass 1: the config file, so that flags (pass 2) override what it says.
  if (const auto code = rover::cli::LoadConfigFile(
          "rover-vehicle", argc, argv, &options.config_file,
          [&](const std::string& path) { return rover::vehicle::LoadVehicleConfigFile(path, &config); }))
    return *code;
  CLI::App app{
      "rover-vehicle: the vehicle process of roverlink. Runs the fixed-rate control loop\n"
      "(commands -> limits -> inverse velocity model -> six wheel rates) over the built-in\n"
      "simulator or real drivers, and publishes rt/rover/state, description, diagnostics.\n"
      "Stops (fail safe) whenever commands are missing, stale or invalid.",
      "rover-vehicle"};
  AddOptions(app, config, options);
  if (const int code = rover::dds::ParseCommandLine(app, argc, argv); code >= 0) return code;
  config.control.vehicle_id = config.vehicle_id;
  if (const auto code = rover::cli::ParseLogLevel("rover-vehicle", config.log_level, &options.log_level))
    return *code;
  if (const rover::Status status = rover::vehicle::ValidateVehicleConfig(config); !status.ok()) {
    std::fprintf(stderr, "rover-vehicle: %s\n", status.message().c_str());
    return rover::cli::kExitUsage;
  }
  if (const rover::Status status = rover::vehicle::LoadReferencedFiles(&config); !status.ok()) {
    std::fprintf(stderr, "rover-vehicle: %s\n", status.message().c_str());
    return rover::cli::kExitUsage;
  }
  return -1;
}

int Fail(const rover::Status& status) {
  ROVER_LOG_ERROR("{}", status.message());
  return rover::cli::ExitCodeFor(status);
}

// --calibrate: the procedure on the configured plant, then out.
int CalibrateOn(const rover::vehicle::VehicleConfig& config, const Options& options,
                rover::hw::Plant& plant) {
  if (const rover::Status active = plant.Activate(); !active.ok()) return Fail(active);
  const int code = rover::vehicle::Calibrate(config, options.calibrate, plant, g_stop);
  if (const rover::Status inactive = plant.Deactivate(); !inactive.ok()) {
    ROVER_LOG_WARN("plant: {}", inactive.message());
  }
  return code;
}

int Run(const rover::vehicle::VehicleConfig& config, const Options& options) {
  namespace vehicle = rover::vehicle;
  const auto& clock = rover::SystemClock::Instance();
  auto created = rover::dds::Participant::Create(
      rover::dds::ToParticipantOptions(options.dds, "rover-vehicle/" + config.vehicle_id));
  if (!created.ok())
    return Fail(rover::Status(rover::StatusCode::kUnavailable, "DDS: " + created.status().message()));
  const std::unique_ptr<rover::dds::Participant> participant = std::move(created).value();
  // Credentials that run out stop the vehicle as a signal would: wheels to zero first.
  const rover::dds::CredentialsWatch credentials(participant->credentials());
  auto setup = vehicle::MakePlant(config, *participant, clock);
  if (!setup.ok()) return Fail(setup.status());
  rover::hw::Plant& plant = *setup->plant;
  if (const rover::Status configured = plant.Configure(); !configured.ok()) return Fail(configured);
  if (!options.calibrate.file.empty()) return CalibrateOn(config, options, plant);
  if (config.imu.calibration_file.empty() && !(config.plant == "sim" && config.sim.imu == "calibrated")) {
    ROVER_LOG_WARN(
        "no IMU calibration file (imu.calibration_file, --imu-calibration): the accelerometers' "
        "horizontal offsets read as joint angles, degrees off; make one with rover-vehicle --calibrate "
        "FILE --calibrate-turn --calibrate-drive (docs/SENSORS.md)");
  }
  auto source = vehicle::MakeConfigurationSource(config, options.estimator, &*setup);
  if (!source.ok()) return Fail(source.status());
  vehicle::VehicleCycle cycle(config, clock, std::move(source).value());
  // The listeners' side of the loop, from the moment the readers exist.
  vehicle::CommandPath commands(cycle, plant, config.event_driven);
  auto endpoints = vehicle::VehicleEndpoints::Create(*participant, config, commands, clock.WallNs());
  if (!endpoints.ok()) return Fail(endpoints.status());
  endpoints->PublishDescription(config, setup->terrain_x_m, setup->terrain_z_m, clock.WallNs());
  const auto schedule = vehicle::LoopSchedule::From(config);
  ROVER_LOG_INFO("vehicle '{}' up: domain {}, plant {}, loop {} Hz, state {} Hz, cmd_timeout {} s",
                 config.vehicle_id, participant->domain_id(), plant.Kind(), config.loop_rate_hz,
                 config.loop_rate_hz / schedule.state_every, config.control.cmd_timeout_s);
  vehicle::StatePublisher publisher(config, *endpoints, plant.Kind(), clock, setup->tap.get(),
                                    cycle.controller());
  if (const rover::Status active = plant.Activate(); !active.ok()) return Fail(active);
  // After every other thread exists (the DDS threads, the publisher's): they keep
  // normal scheduling.
  vehicle::ConfigureRealtimeLoopThread(config);
  vehicle::ControlLoop loop(config, clock, commands, publisher);
  // Returns with the wheels commanded to zero and the final state posted; throws with
  // the wheels commanded to zero.
  loop.Run(g_stop);
  if (const rover::Status inactive = plant.Deactivate(); !inactive.ok()) {
    ROVER_LOG_WARN("plant: {}", inactive.message());
  }
  if (setup->tap) setup->tap->LogSummary();
  ROVER_LOG_INFO("vehicle '{}' stopped after {} cycles ({} missed deadlines): wheels at zero",
                 config.vehicle_id, loop.cycles(), loop.missed_deadlines());
  return credentials.expired() ? rover::cli::kExitRuntime : 0;
}

}  // namespace

int main(int argc, char** argv) {
  rover::vehicle::VehicleConfig config;
  Options options;
  if (const int code = ParseCommandLine(argc, argv, config, options); code >= 0) return code;
  rover::log::Init("rover-vehicle", options.log_level);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    return Run(config, options);
  } catch (const std::exception& e) {
    ROVER_LOG_ERROR("fatal: {}", e.what());
    return 1;
  }
}
