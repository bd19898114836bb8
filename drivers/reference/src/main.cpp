// rover-reference-driver: the reference driver of roverlink's plant contract
// (docs/DRIVERS.md). Publishes sensor frames on rt/rover/sensors at a fixed rate and
// drives the wheels from rt/rover/wheel_cmd, with its own setpoint watchdog. Copy this
// directory, replace StandInHardware with your HardwareInterface, and build it against
// an installed roverlink (find_package(roverlink)).
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <string>

#include "driver.hpp"
#include "rover/common/cli_config.hpp"
#include "rover/common/log.hpp"
#include "rover/dds/cli.hpp"
#include "stand_in_hardware.hpp"

namespace {

constexpr const char* kProgram = "rover-reference-driver";
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");
extern "C" void OnStopSignal(int) { g_stop.store(true); }

void LogCounters(const rover::driver::DriverCounters& c) {
  ROVER_LOG_INFO(
      "stopped: {} frames published ({} not written, {} late periods); setpoints: {} accepted, "
      "{} for another vehicle, {} rejected (non-finite); {} watchdog timeouts",
      c.frames_published, c.frames_not_written, c.late_periods, c.setpoints_accepted,
      c.setpoints_other_vehicle, c.setpoints_rejected, c.watchdog_timeouts);
}

}  // namespace

int main(int argc, char** argv) {
  rover::driver::DriverOptions options;
  rover::dds::DdsCliOptions dds;
  std::string log_level = "info";
  CLI::App app{
      "rover-reference-driver: sensor frames on rt/rover/sensors, wheel setpoints from "
      "rt/rover/wheel_cmd (docs/DRIVERS.md). This build runs on stand-in hardware.",
      kProgram};
  app.add_option("--vehicle-id", options.vehicle_id, "vehicle id of the frames and of the setpoints to take");
  app.add_option("--rate", options.rate_hz, "sensor frames per second [Hz]")->check(CLI::Range(1.0, 2000.0));
  app.add_option("--duration", options.duration_s, "stop after this long [s]; 0 = until SIGINT/SIGTERM")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off");
  rover::dds::AddDdsOptions(app, &dds);
  if (const int code = rover::dds::ParseCommandLine(app, argc, argv); code >= 0) return code;
  rover::log::Level level = rover::log::Level::kInfo;
  if (auto code = rover::cli::ParseLogLevel(kProgram, log_level, &level)) return *code;
  rover::log::Init(kProgram, level);
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);

  auto participant = rover::dds::Participant::Create(rover::dds::ToParticipantOptions(dds, kProgram));
  if (!participant.ok()) {
    ROVER_LOG_ERROR("{}", participant.status().message());
    return rover::cli::kExitRuntime;
  }
  const rover::dds::CredentialsWatch credentials((*participant)->credentials());
  // Replace the stand-in with your hardware (HardwareInterface).
  rover::driver::StandInHardware hardware;
  if (const rover::Status opened = hardware.Open(); !opened.ok()) {
    ROVER_LOG_ERROR("{}", opened.message());
    return rover::cli::kExitRuntime;
  }
  auto driver = rover::driver::Driver::Create(**participant, hardware, options);
  if (!driver.ok()) {
    ROVER_LOG_ERROR("{}", driver.status().message());
    return rover::cli::kExitRuntime;
  }
  ROVER_LOG_INFO("{} on domain {}: {} Hz, setpoint timeout {} s (stand-in hardware)", options.vehicle_id,
                 (*participant)->domain_id(), options.rate_hz, options.setpoint_timeout_s);
  (*driver)->Run(g_stop);
  LogCounters((*driver)->counters());
  return credentials.expired() ? rover::cli::kExitRuntime : rover::cli::kExitOk;
}
