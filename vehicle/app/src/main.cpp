// rover-vehicle: the vehicle process. A fixed-rate control loop that turns operator
// commands into six wheel rates through the kineto-static model, over the built-in
// simulator (default) or real drivers (--plant dds), and publishes its state.
//
// Exit codes: 0 clean stop (SIGINT/SIGTERM or --duration), 1 runtime failure,
// 2 usage or configuration error.
#include <CLI/CLI.hpp>

#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "convert.hpp"
#include "dds_plant.hpp"
#include "estimator_source.hpp"
#include "ros_outputs.hpp"
#include "rover/common/clock.hpp"
#include "rover/common/log.hpp"
#include "rover/common/pi_mutex.hpp"
#include "rover/common/stats.hpp"
#include "rover/dds/cli.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/sim/terrain.hpp"
#include "rover/vehicle/config.hpp"
#include "rover/vehicle/cycle.hpp"
#include "rover/vehicle/plant.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

using rover::NsToS;
using rover::SToNs;
namespace msg = rover::msg;
namespace topics = rover::topics;

struct Options {
  std::string config_file;
  std::string estimator = "estimator";  // or "truth" (simulator only)
  rover::dds::DdsCliOptions dds;
};

int Run(const rover::vehicle::VehicleConfig& config, const Options& options) {
  const auto& clock = rover::SystemClock::Instance();
  std::string error;
  auto participant = rover::dds::Participant::Create(
      rover::dds::ToParticipantOptions(options.dds, "rover-vehicle/" + config.vehicle_id), &error);
  if (!participant) {
    ROVER_LOG_ERROR("DDS: {}", error);
    return 1;
  }

  // Plant.
  std::unique_ptr<rover::vehicle::Plant> plant;
  std::vector<double> terrain_x, terrain_z;
  if (config.plant == "sim") {
    rover::sim::SimOptions sim;
    sim.geometry = config.geometry;
    auto course = rover::sim::BuiltinCourse(config.sim.course);
    if (!course.ok()) course = rover::sim::LoadTerrainFile(config.sim.course);
    if (!course.ok()) {
      ROVER_LOG_ERROR("terrain: {}", course.error);
      return 2;
    }
    sim.course = *course.course;
    sim.seed = config.sim.seed;
    sim.sensor_noise = config.sim.sensor_noise;
    sim.joint_encoders_enabled = config.sim.joint_encoders;
    sim.start_x_m = config.sim.start_x_m;
    // The simulator's W starts at the body's start on the course (x along the
    // unrolled track), so the published profile is shifted into W as well.
    const double start_x =
        std::isnan(sim.start_x_m) ? sim.course.start_x_m : sim.start_x_m;
    for (const auto& p : sim.course.left) {
      terrain_x.push_back(p.x_m - start_x);
      terrain_z.push_back(p.z_m);
    }
    plant = std::make_unique<rover::vehicle::SimPlant>(sim, config.loop_rate_hz, config.sim.rate_hz);
  } else {
    plant = rover::vehicle::DdsPlant::Create(*participant, config.vehicle_id,
                                             config.sensor_timeout_s, clock, &error);
    if (!plant) {
      ROVER_LOG_ERROR("DDS plant: {}", error);
      return 1;
    }
  }

  std::unique_ptr<rover::vehicle::ConfigurationSource> source;
  if (options.estimator == "truth") {
    if (plant->Truth() == nullptr) {
      ROVER_LOG_ERROR("--estimator truth needs the simulator plant");
      return 2;
    }
    source = std::make_unique<rover::vehicle::TruthConfigurationSource>(plant->Truth());
  } else {
    source = rover::vehicle::MakeEstimatorSource(config);
  }
  rover::vehicle::VehicleCycle cycle(config, clock, std::move(source));
  // Serialises DDS callbacks with the control cycle; priority inheritance because the
  // loop thread may be SCHED_FIFO and the callbacks are not (rover/common/pi_mutex.hpp).
  rover::PiMutex cycle_mutex;
  // Event-driven command path (docs/CONTROL.md): with a plant that takes setpoints
  // between cycles (real drivers), an accepted command goes through the limits and the
  // inverse model and out to the plant in the DDS callback, under cycle_mutex; the loop
  // then writes its own setpoints under the same lock, so the two never interleave.
  const bool event_path = config.event_driven && plant->TakesSetpointsBetweenCycles();
  bool shutting_down = false;  // under cycle_mutex
  const auto apply_now = [&] {  // the caller holds cycle_mutex
    if (!event_path || shutting_down) return;
    const auto& a = cycle.ApplyNow();
    plant->Apply(a.wheel_command_radps, a.wheels_enabled, 0.0);
  };

  // Endpoints.
  using rover::dds::Reader;
  using rover::dds::SampleMeta;
  using rover::dds::Writer;
  auto state_writer = Writer<msg::VehicleStatePubSubType>::Create(*participant, topics::kState, &error);
  auto desc_writer =
      Writer<msg::VehicleDescriptionPubSubType>::Create(*participant, topics::kDescription, &error);
  auto diag_writer =
      Writer<msg::DiagnosticsPubSubType>::Create(*participant, topics::kDiagnostics, &error);
  if (!state_writer || !desc_writer || !diag_writer) {
    ROVER_LOG_ERROR("DDS: {}", error);
    return 1;
  }
  std::atomic<uint64_t> commands_received{0};
  auto cmd_reader = Reader<msg::BodyTwistCommandPubSubType>::Create(
      *participant, topics::kRoverCmd,
      [&](const msg::BodyTwistCommand& in, const SampleMeta&) {
        const auto cmd = rover::vehicle::FromIdl(in);
        std::lock_guard<rover::PiMutex> lock(cycle_mutex);
        const auto verdict = cycle.controller().OnCommand(cmd);
        if (verdict != rover::control::Verdict::kOtherVehicle) commands_received.fetch_add(1);
        if (verdict == rover::control::Verdict::kAccepted ||
            verdict == rover::control::Verdict::kClamped) {
          apply_now();
        }
        if (verdict == rover::control::Verdict::kNonFinite ||
            verdict == rover::control::Verdict::kStale) {
          ROVER_LOG_WARN("rt/rover/cmd seq {} from '{}': {}", cmd.seq, cmd.operator_id,
                         rover::control::VerdictName(verdict));
        }
      },
      &error);
  // rt/cmd_vel: a Twist, or a TwistStamped with cmd_vel.stamped (one type per topic).
  const auto on_cmd_vel = [&](const rover::control::CmdVel& cmd) {
    std::lock_guard<rover::PiMutex> lock(cycle_mutex);
    commands_received.fetch_add(1);
    const auto verdict = cycle.controller().OnCmdVel(cmd);
    if (verdict == rover::control::Verdict::kNonFinite) {
      ROVER_LOG_WARN("rt/cmd_vel: rejected a non-finite twist");
    } else if (verdict == rover::control::Verdict::kStale) {
      ROVER_LOG_DEBUG("rt/cmd_vel: rejected a stale stamp");
    } else {
      apply_now();
    }
  };
  std::unique_ptr<Reader<geometry_msgs::msg::dds_::Twist_PubSubType>> cmd_vel_reader;
  std::unique_ptr<Reader<geometry_msgs::msg::dds_::TwistStamped_PubSubType>> cmd_vel_stamped_reader;
  if (config.cmd_vel_stamped) {
    cmd_vel_stamped_reader = Reader<geometry_msgs::msg::dds_::TwistStamped_PubSubType>::Create(
        *participant, topics::kCmdVelStamped,
        [&](const geometry_msgs::msg::dds_::TwistStamped_& in, const SampleMeta&) {
          on_cmd_vel(rover::vehicle::FromIdl(in));
        },
        &error);
  } else {
    cmd_vel_reader = Reader<geometry_msgs::msg::dds_::Twist_PubSubType>::Create(
        *participant, topics::kCmdVel,
        [&](const geometry_msgs::msg::dds_::Twist_& in, const SampleMeta&) {
          on_cmd_vel(rover::vehicle::FromIdl(in));
        },
        &error);
  }
  auto estop_reader = Reader<msg::EmergencyStopPubSubType>::Create(
      *participant, topics::kEstop,
      [&](const msg::EmergencyStop& in, const SampleMeta&) {
        const auto e = rover::vehicle::FromIdl(in);
        std::lock_guard<rover::PiMutex> lock(cycle_mutex);
        if (cycle.controller().OnEmergencyStop(e)) {
          if (e.engaged) {
            ROVER_LOG_WARN("E-STOP engaged by '{}': {}", e.operator_id, e.reason);
          } else {
            ROVER_LOG_INFO("e-stop cleared by '{}'; waiting for a fresh enabled command",
                           e.operator_id);
          }
        }
      },
      &error);
  if (!cmd_reader || (!cmd_vel_reader && !cmd_vel_stamped_reader) || !estop_reader) {
    ROVER_LOG_ERROR("DDS: {}", error);
    return 1;
  }

  msg::VehicleDescription description;
  rover::vehicle::ToIdl(config, terrain_x, terrain_z, clock.WallNs(), &description);
  desc_writer->Write(description);
  std::unique_ptr<rover::vehicle::RosOutputs> ros_outputs;
  if (config.ros.enabled) {
    ros_outputs = rover::vehicle::RosOutputs::Create(*participant, config, clock.WallNs(), &error);
    if (!ros_outputs) {
      ROVER_LOG_ERROR("DDS (ROS 2 outputs): {}", error);
      return 1;
    }
  }

  // Timer slack (50 us by default for normal threads) would be added to every wake-up.
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  const int64_t spin_ns = SToNs(config.spin_us * 1e-6);
  const bool warm = spin_ns > 0 && config.warm_caches;
  const double period_s = 1.0 / config.loop_rate_hz;
  const int64_t period_ns = SToNs(period_s);
  const int state_every =
      std::max(1, static_cast<int>(std::lround(config.loop_rate_hz / config.state_rate_hz)));
  const int64_t diag_period_ns = SToNs(1.0 / config.diagnostics_rate_hz);
  ROVER_LOG_INFO("vehicle '{}' up: domain {}, plant {}, loop {} Hz, state {} Hz, cmd_timeout {} s",
                 config.vehicle_id, participant->domain_id(), plant->Kind(), config.loop_rate_hz,
                 config.loop_rate_hz / state_every, config.control.cmd_timeout_s);

  // rt/rover/state is written by its own thread at normal priority: the forward model
  // and traction ellipsoid it needs (monitoring, no control decision depends on them),
  // the IDL conversion and the DDS write stay out of the control loop. The loop hands
  // over a copy of the cycle's output; a slow writer only ever sees the newest one.
  // rt/rover/diagnostics likewise, once per diagnostics period.
  uint64_t state_seq = 0;
  struct StateSnapshot {
    rover::vehicle::CycleOutput cycle;
    rover::sim::GroundTruth truth;
    bool has_truth = false;
    int64_t stamp_ns = 0;
    uint64_t seq = 0;
  };
  struct Mailbox {
    rover::PiMutex mutex;
    std::condition_variable_any ready;
    bool stop = false;
    bool state_pending = false;
    bool diag_pending = false;
    StateSnapshot state;
    rover::vehicle::LoopDiagnostics diag;
  } box;
  std::thread state_thread([&] {
    StateSnapshot snap;
    rover::vehicle::LoopDiagnostics loop;
    msg::VehicleState state_msg;
    msg::Diagnostics diag_msg;
    uint64_t diag_seq = 0;
    for (;;) {
      bool state_due = false;
      bool diag_due = false;
      {
        std::unique_lock<rover::PiMutex> lock(box.mutex);
        box.ready.wait(lock, [&] { return box.state_pending || box.diag_pending || box.stop; });
        if (!box.state_pending && !box.diag_pending) return;  // stopping, all written
        if ((state_due = box.state_pending)) snap = box.state;
        if ((diag_due = box.diag_pending)) loop = box.diag;
        box.state_pending = box.diag_pending = false;
      }
      if (state_due) {
        rover::vehicle::ComputeMonitoring(config, &snap.cycle);
        const rover::vehicle::StateExtras extras{snap.stamp_ns, snap.seq,
                                                 snap.has_truth ? &snap.truth : nullptr};
        rover::vehicle::ToIdl(config, snap.cycle, extras, &state_msg);
        state_writer->Write(state_msg);
        if (ros_outputs) ros_outputs->PublishState(snap.cycle, snap.stamp_ns);
      }
      if (diag_due) {
        rover::vehicle::ToIdl(config, loop, plant->Kind(), ++diag_seq, &diag_msg);
        diag_writer->Write(diag_msg);
        if (ros_outputs) ros_outputs->PublishDiagnostics(loop, snap.cycle, plant->Kind(), loop.stamp_ns);
      }
    }
  });
  // Real-time scheduling and CPU pinning for this (the loop) thread only. Threads
  // inherit both from their creator, so this comes after every other thread exists:
  // the DDS threads (created with the participant) and the state thread above keep
  // normal scheduling.
  if (config.loop_cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(config.loop_cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) {
      ROVER_LOG_WARN("cannot pin the loop thread to CPU {} ({}); running unpinned",
                     config.loop_cpu, std::strerror(errno));
    } else {
      ROVER_LOG_INFO("loop thread: pinned to CPU {}", config.loop_cpu);
    }
  }
  if (config.realtime_priority > 0) {
    sched_param param{};
    param.sched_priority = config.realtime_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
      ROVER_LOG_WARN("cannot use SCHED_FIFO priority {} ({}); running with normal scheduling",
                     config.realtime_priority, std::strerror(errno));
    } else {
      if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
        ROVER_LOG_WARN("mlockall failed ({}); page faults may add jitter", std::strerror(errno));
      }
      ROVER_LOG_INFO("loop thread: SCHED_FIFO priority {}", config.realtime_priority);
    }
  }

  // The loop's side: a copy under the lock, then a wake-up.
  const auto post_state = [&](const rover::vehicle::CycleOutput& out) {
    {
      std::lock_guard<rover::PiMutex> lock(box.mutex);
      box.state.cycle = out;
      box.state.has_truth = plant->Truth() != nullptr;
      if (box.state.has_truth) box.state.truth = *plant->Truth();
      box.state.stamp_ns = clock.WallNs();
      box.state.seq = ++state_seq;
      box.state_pending = true;
    }
    box.ready.notify_one();
  };

  rover::RollingStats period_stats(1000), compute_stats(1000), plant_stats(1000);
  std::vector<rover::sim::SensorFrame> frames;
  frames.reserve(64);
  rover::control::Counters counters;  // read under cycle_mutex when diagnostics are due
  uint64_t cycles = 0, missed = 0;
  uint64_t commands_at_last_diag = 0;
  rover::control::Mode last_mode = rover::control::Mode::kStarting;
  const int64_t start_ns = clock.MonotonicNs();
  int64_t next_ns = start_ns + period_ns;
  int64_t last_cycle_ns = start_ns;
  int64_t next_diag_ns = start_ns + diag_period_ns;
  const int64_t end_ns = config.duration_s > 0 ? start_ns + SToNs(config.duration_s) : INT64_MAX;

  while (!g_stop.load() && clock.MonotonicNs() < end_ns) {
    if (warm) {
      // The spin window starts here: use its first microseconds to bring the cycle's
      // code and data back into the caches, then spin to the deadline.
      rover::SleepUntilMonotonicNs(next_ns - spin_ns);
      cycle.Rehearse();
    }
    rover::SleepUntilMonotonicNs(next_ns, spin_ns);
    if (g_stop.load()) break;
    const int64_t wake_ns = clock.MonotonicNs();
    period_stats.Add(NsToS(wake_ns - last_cycle_ns));
    last_cycle_ns = wake_ns;

    const char* why = "";
    const bool healthy = plant->Healthy(&why);
    ++cycles;
    const bool state_slot = cycles % static_cast<uint64_t>(state_every) == 0;
    rover::control::Mode mode;
    int64_t plant_ns = 0;
    const bool diag_due = wake_ns >= next_diag_ns;
    // The lock covers what the DDS callbacks share (the controller; with the event path
    // also the setpoint write and the estimate copy) and nothing else: the estimator and
    // the cycle's output are this thread's alone.
    const rover::vehicle::CycleOutput* computed = nullptr;
    int64_t plant_start_ns = 0;
    {
      std::lock_guard<rover::PiMutex> lock(cycle_mutex);
      computed = &cycle.Compute(period_s, healthy, why);
      if (diag_due) counters = cycle.controller().counters();
      // With the event path the setpoint write is serialised with the callbacks' writes.
      plant_start_ns = clock.MonotonicNs();
      if (event_path) plant->Apply(computed->wheel_command_radps, computed->wheels_enabled, period_s);
    }
    mode = computed->control.mode;
    // The plant's time (the simulator's substeps, or a DDS write) is measured apart
    // from the vehicle's own compute: with real drivers it is not ours.
    if (!event_path) {
      plant_start_ns = clock.MonotonicNs();
      plant->Apply(computed->wheel_command_radps, computed->wheels_enabled, period_s);
    }
    frames.clear();
    plant->TakeSensorFrames(&frames);
    plant_ns = clock.MonotonicNs() - plant_start_ns;
    cycle.Observe(frames);
    if (event_path) {
      std::lock_guard<rover::PiMutex> lock(cycle_mutex);
      cycle.ShareEstimate();
    }
    const int64_t done_ns = clock.MonotonicNs();
    compute_stats.Add(NsToS(done_ns - wake_ns - plant_ns));
    plant_stats.Add(NsToS(plant_ns));
    const auto& out = cycle.output();  // only this thread calls Compute/Observe
    const bool mode_changed = mode != last_mode;
    if (mode_changed) {
      ROVER_LOG_INFO("mode {} -> {}{}{}", rover::control::ModeName(last_mode),
                     rover::control::ModeName(out.control.mode), *out.control.detail ? ": " : "",
                     out.control.detail);
      last_mode = out.control.mode;
    }

    // State at its rate, and at once on a mode change (operators see stops without
    // waiting for the next slot).
    if (mode_changed || state_slot) post_state(out);
    if (diag_due) {
      // Percentiles, formatting and the write happen on the state thread.
      const uint64_t cmds = commands_received.load();
      {
        std::lock_guard<rover::PiMutex> lock(box.mutex);
        rover::vehicle::LoopDiagnostics& d = box.diag;
        d.period_s = period_stats;
        d.compute_s = compute_stats;
        d.plant_s = plant_stats;
        d.counters = counters;
        d.cycles = cycles;
        d.missed_deadlines = missed;
        d.command_rate_hz =
            static_cast<double>(cmds - commands_at_last_diag) / NsToS(diag_period_ns);
        d.plant_healthy = healthy;
        d.plant_detail = why;
        d.stamp_ns = clock.WallNs();
        box.diag_pending = true;
      }
      box.ready.notify_one();
      commands_at_last_diag = cmds;
      next_diag_ns += diag_period_ns;
    }

    next_ns += period_ns;
    const int64_t now_ns = clock.MonotonicNs();
    if (now_ns > next_ns) {
      // Overran a whole period: count it and re-anchor instead of bursting to catch up.
      missed += static_cast<uint64_t>((now_ns - next_ns) / period_ns + 1);
      next_ns = now_ns + period_ns;
    }
  }

  // Shutdown: zero wheel rates first, then say so (through the state thread, which
  // writes everything still pending before it ends), then leave.
  {
    std::lock_guard<rover::PiMutex> lock(cycle_mutex);
    shutting_down = true;  // no event-driven setpoint after the zero one
    plant->Apply(rover::model::WheelRates::Zero(), false, period_s);
  }
  {
    rover::vehicle::CycleOutput out;
    {
      std::lock_guard<rover::PiMutex> lock(cycle_mutex);
      out = cycle.output();
    }
    out.wheel_command_radps.setZero();
    out.control.mode = rover::control::Mode::kStopped;
    out.control.detail = "vehicle shutting down";
    out.control.limited.setZero();
    post_state(out);
  }
  {
    std::lock_guard<rover::PiMutex> lock(box.mutex);
    box.stop = true;
  }
  box.ready.notify_one();
  state_thread.join();
  ROVER_LOG_INFO("vehicle '{}' stopped after {} cycles ({} missed deadlines): wheels at zero",
                 config.vehicle_id, cycles, missed);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  rover::vehicle::VehicleConfig config;
  Options options;

  // Pass 1: the config file, so that flags (pass 2) override what it says.
  options.config_file = rover::dds::PreParseConfigPath(argc, argv);
  if (!options.config_file.empty()) {
    std::string error;
    if (const rover::Status status = rover::vehicle::LoadVehicleConfigFile(options.config_file, &config);
        !status.ok()) {
      std::fprintf(stderr, "rover-vehicle: %s\n", status.message().c_str());
      return 2;
    }
  }

  CLI::App app{
      "rover-vehicle: the vehicle process of roverlink. Runs the fixed-rate control loop\n"
      "(commands -> limits -> inverse velocity model -> six wheel rates) over the built-in\n"
      "simulator or real drivers, and publishes rt/rover/state, description, diagnostics.\n"
      "Stops (fail safe) whenever commands are missing, stale or invalid.",
      "rover-vehicle"};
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
  app.add_option("--cmd-timeout", config.control.cmd_timeout_s,
                 "stop when no valid command for this long [s]")
      ->check(CLI::Range(0.01, 10.0));
  app.add_option("--plant", config.plant, "sim (built-in simulator) or dds (real drivers)")
      ->check(CLI::IsMember({"sim", "dds"}));
  app.add_option("--course", config.sim.course,
                 "simulator terrain: built-in name (flat, ramp15, step40, stairs, side, rough) "
                 "or a terrain file");
  app.add_option("--seed", config.sim.seed, "simulator seed");
  app.add_option("--start-x", config.sim.start_x_m, "simulator start position on the course [m]");
  app.add_flag("!--no-joint-encoders", config.sim.joint_encoders,
               "simulate no passive-joint encoders (IMU-only estimation)");
  app.add_flag("!--no-sensor-noise", config.sim.sensor_noise, "simulate exact sensors");
  app.add_option("--estimator", options.estimator,
                 "configuration source: estimator (default) or truth (simulator truth)")
      ->check(CLI::IsMember({"estimator", "truth"}));
  app.add_option("--step-height", config.climb_step_height_m,
                 "step height assumed by the published climb margin [m]");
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
  if (const int code = rover::dds::ParseCommandLine(app, argc, argv); code >= 0) return code;

  config.control.vehicle_id = config.vehicle_id;
  rover::log::Level level{};
  if (!rover::log::ParseLevel(config.log_level, &level)) {
    std::fprintf(stderr, "rover-vehicle: unknown log level '%s'\n", config.log_level.c_str());
    return 2;
  }
  std::string error;
  if (const rover::Status status = rover::vehicle::ValidateVehicleConfig(config); !status.ok()) {
    std::fprintf(stderr, "rover-vehicle: %s\n", status.message().c_str());
    return 2;
  }
  rover::log::Init("rover-vehicle", level);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    return Run(config, options);
  } catch (const std::exception& e) {
    ROVER_LOG_ERROR("fatal: {}", e.what());
    return 1;
  }
}
