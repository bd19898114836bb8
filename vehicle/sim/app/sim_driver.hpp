#pragma once
// rover-sim's driver side (docs/SIM.md): the simulator behind the same DDS contract
// as a real robot's drivers. Setpoints in on rt/rover/wheel_cmd (its vehicle id
// only), the motors (sim::Drivetrain) between them and the simulator, one sensor frame
// per step out on rt/rover/sensors through the faults (sim::FrameFaults), the truth of
// every frame on rt/rover/sim/truth and the course once on rt/rover/sim/terrain.
//
// Threads: the DDS listener thread only stores the newest setpoint (under a mutex);
// the thread that calls Run steps, samples and publishes.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>

#include "rover/common/clock.hpp"
#include "rover/common/status.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/hw/wire.hpp"
#include "rover/sim/drivetrain.hpp"
#include "rover/sim/frame_faults.hpp"
#include "rover/sim/simulator.hpp"
#include "rover_msgsPubSubTypes.h"
#include "sim_config.hpp"

namespace rover::sim_app {

/// What a run did, for the summary line: counted by the stepping thread.
struct SimDriverCounters {
  uint64_t steps = 0;
  uint64_t write_failures = 0;     ///< sensor frames or truths DDS refused
  uint64_t truths = 0;             ///< truths published (one per simulated frame)
  uint64_t setpoint_timeouts = 0;  ///< times the watchdog started braking
  uint64_t missed_deadlines = 0;   ///< times the loop fell two periods behind and restarted from now
};

/// What the newest setpoint asks for at a given time.
enum class SetpointState { kEnabled, kDisabled, kTimedOut };

class SimDriver {
 public:
  /// The endpoints and the simulator; kInternal when DDS refuses an endpoint.
  /// `config` must have passed FinishSimConfig.
  [[nodiscard]] static Result<std::unique_ptr<SimDriver>> Create(dds::Participant& participant,
                                                                 const SimAppConfig& config,
                                                                 sim::TerrainCourse course,
                                                                 const Clock& clock);
  ~SimDriver();
  SimDriver(const SimDriver&) = delete;
  SimDriver& operator=(const SimDriver&) = delete;

  /// Publishes the course, then steps at the configured rate on absolute monotonic
  /// deadlines until `stop` or the configured duration.
  void Run(const std::atomic<bool>& stop);
  /// One line: frames stepped, published and what the faults did to them.
  void LogSummary() const;

 private:
  SimDriver(const SimAppConfig& config, sim::TerrainCourse course, const Clock& clock);
  void OnSetpoint(const msg::WheelCommand& command);
  /// The newest setpoint's rates into *rates and whether to follow them: only when it
  /// is enabled and within the setpoint timeout.
  SetpointState CurrentSetpoint(int64_t now_ns, model::WheelRates* rates);
  /// One step and sample for the deadline `deadline_ns` (monotonic): the world advances
  /// by the time since the previous deadline, one period unless the loop restarted
  /// after a missed deadline, so that the physics agrees with the stamps.
  void Step(int64_t deadline_ns);
  void PublishDue(double t_s);

  SimAppConfig config_;
  sim::TerrainCourse course_;
  const Clock& clock_;
  sim::Simulator sim_;
  sim::Drivetrain drivetrain_;
  std::unique_ptr<sim::FrameFaults> faults_;  // a large fixed queue: on the heap
  double dt_s_;
  int64_t period_ns_;
  int64_t start_ns_ = 0;
  int64_t start_wall_ns_ = 0;  ///< the wall clock at start_ns_: the frames' stamps count from it
  uint64_t seq_ = 0;
  SetpointState setpoint_state_ = SetpointState::kTimedOut;  // none yet
  SimDriverCounters counters_;

  std::mutex mutex_;  // guards setpoint_, setpoint_received_ns_, have_setpoint_
  hw::WheelSetpoint setpoint_;
  int64_t setpoint_received_ns_ = 0;
  bool have_setpoint_ = false;
  std::atomic<uint64_t> setpoints_{0};        ///< taken (this vehicle's)
  std::atomic<uint64_t> setpoints_other_{0};  ///< ignored: another vehicle's

  int64_t last_deadline_ns_ = 0;  ///< of the previous step; 0: none yet

  msg::SensorFrame wire_frame_;
  msg::SimTruth wire_truth_;
  hw::SensorFrame frame_;
  std::unique_ptr<dds::Writer<msg::SensorFramePubSubType>> sensors_;
  std::unique_ptr<dds::Writer<msg::SimTruthPubSubType>> truth_;
  std::unique_ptr<dds::Writer<msg::TerrainProfilePubSubType>> terrain_;
  std::unique_ptr<dds::Reader<msg::WheelCommandPubSubType>> wheel_cmd_;  // last: goes first
};

}  // namespace rover::sim_app
