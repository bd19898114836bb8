#pragma once
// What the whole-stack benchmarks (stack_bench, secure_bench, live_bench) share: a
// participant or exit, percentiles of a sample, a process's CPU time, the vehicle's
// latest rt/rover/diagnostics, and the two measurements they all make the same way:
// command -> wheel setpoint latency through rover-vehicle with the DDS plant (this
// process plays the drivers), and process start -> first rt/rover/state.
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "process.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::bench {

/// A participant on `domain`; prints `tool: <error>` and exits 1 if it cannot be made.
std::unique_ptr<dds::Participant> MakeParticipant(const std::string& tool, int domain,
                                                  const std::string& name,
                                                  const dds::SecurityOptions& security = {});

struct Percentiles {
  double p50 = 0, p99 = 0, max = 0;  // in the sample's unit
  std::size_t n = 0;
};
Percentiles Summarise(const std::vector<double>& samples);

/// User + system CPU time of a process so far [s] (0 if it is gone).
double CpuSeconds(pid_t pid);

/// Each process's CPU over `seconds` after `warmup` (discovery and start-up are not
/// "nominal") [% of one core]. A process that died (or never started) would read as
/// 0 %: this prints its log and exits 1 instead.
std::vector<double> MeasureCpuPercent(const std::string& tool,
                                      const std::vector<testing::Process*>& processes,
                                      std::chrono::milliseconds warmup, double seconds);

/// The newest rt/rover/diagnostics seen on a participant: the vehicle's own loop timing.
class LatestDiagnostics {
 public:
  explicit LatestDiagnostics(dds::Participant& participant);
  [[nodiscard]] std::optional<msg::Diagnostics> Get() const;

 private:
  mutable std::mutex m_;
  std::optional<msg::Diagnostics> latest_;
  std::unique_ptr<dds::Reader<msg::DiagnosticsPubSubType>> reader_;  // last: goes first
};

struct WheelLatencyOptions {
  std::string tool;                       ///< for messages
  std::vector<std::string> vehicle_argv;  ///< rover-vehicle with --domain, --plant dds, ...
  /// rover-sim with --domain ...: it is the drivers, and this process only listens to the
  /// wheel setpoints and sensor frames on the wire. Empty: this process is the drivers.
  std::vector<std::string> sim_argv;
  double seconds = 20.0;  ///< length of the run
  /// A setpoint "moved" when it is this far toward the new target [rad/s].
  double moved_radps = 1e-4;
  unsigned seed = 20261213;  ///< the toggles' seeded jitter
  std::chrono::seconds discovery_timeout{20};
};

struct WheelLatency {
  Percentiles latency_s;
  /// A sensor frame written by the drivers -> the first rt/rover/state whose estimate
  /// has seen it (its sensor_seq), received here: the state rate's slot included.
  Percentiles frame_to_state_s;
  std::optional<msg::Diagnostics> diagnostics;  ///< the vehicle's last of the run
  /// The largest change between two successive enabled setpoints at a steady command:
  /// the detector's floor (it must stay well under moved_radps).
  double noise_radps = 0.0;
};

/// Drives rover-vehicle (started here with options.vehicle_argv on `participant`'s
/// domain) at 50 Hz, toggling vx between 0.2 and 0.3 m/s every 0.5 s plus a seeded
/// random part (a fixed interval would lock the toggles to one phase of the loop), and
/// times each toggle to the first setpoint that moved toward the new target; and each
/// frame (written by this process as the drivers, or received here from rover-sim) to
/// the first state that names it.
WheelLatency MeasureCommandToWheel(dds::Participant& participant, const WheelLatencyOptions& options);

/// Starts rover-vehicle (`vehicle_argv`, on `participant`'s domain) and returns the
/// time to the first rt/rover/state `participant` receives [s]; -1 on timeout.
double StartToFirstState(dds::Participant& participant, const std::vector<std::string>& vehicle_argv,
                         std::chrono::seconds timeout);

}  // namespace rover::bench
