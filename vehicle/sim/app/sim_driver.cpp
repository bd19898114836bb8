#include "sim_driver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include "rover/common/log.hpp"
#include "rover/sim/sim_wire.hpp"

namespace rover::sim_app {
namespace {

sim::SimOptions MakeSimOptions(const SimAppConfig& c, const sim::TerrainCourse& course) {
  sim::SimOptions o;
  if (c.imu == "calibrated") sim::UseCalibratedSensors(&o);
  o.imu_unit_seed = c.imu_unit_seed;
  o.geometry = c.geometry;
  o.course = course;
  o.start_x_m = c.start_x_m;
  o.seed = c.seed;
  o.sensor_noise = c.sensor_noise;
  o.joint_encoders_enabled = c.joint_encoders;
  return o;
}

}  // namespace

SimDriver::SimDriver(const SimAppConfig& config, sim::TerrainCourse course, const Clock& clock)
    : config_(config),
      course_(std::move(course)),
      clock_(clock),
      sim_(MakeSimOptions(config, course_)),
      drivetrain_(config.drivetrain),
      faults_(std::make_unique<sim::FrameFaults>(config.faults)),
      dt_s_(1.0 / config.rate_hz),
      period_ns_(std::max<int64_t>(1, std::llround(1e9 / config.rate_hz))) {}

SimDriver::~SimDriver() = default;

Result<std::unique_ptr<SimDriver>> SimDriver::Create(dds::Participant& participant,
                                                     const SimAppConfig& config, sim::TerrainCourse course,
                                                     const Clock& clock) {
  std::unique_ptr<SimDriver> self(new SimDriver(config, std::move(course), clock));
  ROVER_ASSIGN_OR_RETURN(self->sensors_,
                         dds::Writer<msg::SensorFramePubSubType>::Create(participant, topics::kSensors));
  ROVER_ASSIGN_OR_RETURN(self->truth_,
                         dds::Writer<msg::SimTruthPubSubType>::Create(participant, topics::kSimTruth));
  ROVER_ASSIGN_OR_RETURN(
      self->terrain_, dds::Writer<msg::TerrainProfilePubSubType>::Create(participant, topics::kSimTerrain));
  SimDriver* raw = self.get();
  ROVER_ASSIGN_OR_RETURN(self->wheel_cmd_, dds::Reader<msg::WheelCommandPubSubType>::Create(
                                               participant, topics::kWheelCmd,
                                               [raw](const msg::WheelCommand& c, const dds::SampleMeta&) {
                                                 raw->OnSetpoint(c);
                                               }));
  return Result<std::unique_ptr<SimDriver>>(std::move(self));
}

void SimDriver::OnSetpoint(const msg::WheelCommand& command) {
  // Drivers answer to their own vehicle only: the topic is shared by every vehicle.
  if (command.vehicle_id() != config_.vehicle_id) {
    setpoints_other_.fetch_add(1);
    return;
  }
  const int64_t now_ns = clock_.MonotonicNs();
  std::lock_guard<std::mutex> lock(mutex_);
  setpoint_ = hw::FromWire(command);
  setpoint_received_ns_ = now_ns;
  have_setpoint_ = true;
  setpoints_.fetch_add(1);
}

SetpointState SimDriver::CurrentSetpoint(int64_t now_ns, model::WheelRates* rates) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Timed from its arrival, on this process's clock: the vehicle's stamp is another
  // process's clock, which a driver need not trust.
  if (!have_setpoint_ || NsToS(now_ns - setpoint_received_ns_) > config_.setpoint_timeout_s) {
    return SetpointState::kTimedOut;
  }
  if (!setpoint_.enable) return SetpointState::kDisabled;
  for (std::size_t i = 0; i < 6; ++i) (*rates)(static_cast<Eigen::Index>(i)) = setpoint_.wheel_rate_radps[i];
  return SetpointState::kEnabled;
}

void SimDriver::Step(int64_t deadline_ns) {
  const double t_s = NsToS(deadline_ns - start_ns_);
  // After a missed deadline the step covers the time the loop skipped instead of losing
  // it; the simulator takes at most 1 s per step.
  const double dt_s = last_deadline_ns_ == 0 ? dt_s_ : std::min(1.0, NsToS(deadline_ns - last_deadline_ns_));
  last_deadline_ns_ = deadline_ns;
  model::WheelRates setpoint = model::WheelRates::Zero();
  const SetpointState state = CurrentSetpoint(clock_.MonotonicNs(), &setpoint);
  if (state == SetpointState::kTimedOut && setpoint_state_ != SetpointState::kTimedOut) {
    ROVER_LOG_INFO("rover-sim: no setpoint for {} s: braking to zero", config_.setpoint_timeout_s);
    ++counters_.setpoint_timeouts;
  }
  setpoint_state_ = state;
  const bool enable = state == SetpointState::kEnabled;
  // The simulator turns the wheels at the motors' actual rates, so its encoders (angles
  // and the drivers' speed estimate) measure those, never the setpoint.
  const model::WheelRates& actual = drivetrain_.Step(setpoint, enable, dt_s);
  if (sim_.Step(actual, dt_s) != sim::StepStatus::kOk) return;
  ++counters_.steps;
  frame_ = sim_.LatestSensors();
  frame_.seq = ++seq_;
  // The stamp is the drivers' clock at the sample: the wall clock of the step's own
  // instant (the start plus the simulated time), so that the stamps' steps are exactly
  // the simulated dt however late this thread woke, as a driver that stamps at sampling.
  frame_.stamp_s = NsToS(start_wall_ns_ + (deadline_ns - start_ns_));
  faults_->Corrupt(&frame_, t_s);
  // The truth names the frame as it goes on the wire (after a clock-step fault too).
  hw::ToWire(frame_, config_.vehicle_id, &wire_frame_);
  sim::ToWire(sim_.Truth(), config_.vehicle_id, wire_frame_.stamp_ns(), frame_.seq, &wire_truth_);
  if (truth_->Write(wire_truth_)) {
    ++counters_.truths;
  } else {
    ++counters_.write_failures;
  }
  faults_->Push(frame_, t_s);
}

void SimDriver::PublishDue(double t_s) {
  while (faults_->Pop(t_s, &frame_)) {
    hw::ToWire(frame_, config_.vehicle_id, &wire_frame_);
    if (!sensors_->Write(wire_frame_)) ++counters_.write_failures;
  }
}

void SimDriver::Run(const std::atomic<bool>& stop) {
  msg::TerrainProfile profile;
  sim::ToWire(course_, config_.start_x_m, config_.course, config_.vehicle_id, clock_.WallNs(), &profile);
  if (!terrain_->Write(profile)) ROVER_LOG_WARN("rover-sim: rt/rover/sim/terrain was not written");
  start_ns_ = clock_.MonotonicNs();
  start_wall_ns_ = clock_.WallNs();
  const int64_t end_ns =
      config_.duration_s > 0.0 ? start_ns_ + SToNs(config_.duration_s) : std::numeric_limits<int64_t>::max();
  int64_t next_step_ns = start_ns_;
  while (!stop.load()) {
    const int64_t now_ns = clock_.MonotonicNs();
    if (now_ns >= end_ns) break;
    if (now_ns >= next_step_ns) {
      Step(next_step_ns);
      next_step_ns += period_ns_;
      // Far behind (a stopped process, an overloaded machine): start again from now
      // instead of a burst of catch-up steps.
      if (now_ns > next_step_ns + period_ns_) {
        ++counters_.missed_deadlines;
        next_step_ns = now_ns + period_ns_;
      }
    }
    PublishDue(NsToS(clock_.MonotonicNs() - start_ns_));
    // Wake for the next step or the next delayed frame, whichever is first.
    int64_t wake_ns = std::min(next_step_ns, end_ns);
    const double release_s = faults_->NextReleaseS();
    if (std::isfinite(release_s)) wake_ns = std::min(wake_ns, start_ns_ + SToNs(release_s));
    SleepUntilMonotonicNs(wake_ns);
  }
  // Reliable readers (a recorder) get the last truths before the writer goes.
  truth_->WaitForAcknowledgments(std::chrono::milliseconds(500));
  sensors_->WaitForAcknowledgments(std::chrono::milliseconds(500));
}

void SimDriver::LogSummary() const {
  const sim::FrameFaultStats& f = faults_->Stats();
  const SimDriverCounters& c = counters_;
  ROVER_LOG_INFO(
      "rover-sim '{}' stopped: {} steps, {} frames published, {} truths; faults: {} dropped, {} stalled, {} "
      "duplicated, {} reordered, {} corrupted, {} overflowed, {} still queued; {} write failures, {} missed "
      "deadlines; setpoints: {} taken, {} of other vehicles ignored, {} timeouts",
      config_.vehicle_id, c.steps, f.published, c.truths, f.dropped, f.stalled, f.duplicated, f.reordered,
      f.corrupted, f.overflowed, faults_->Queued(), c.write_failures, c.missed_deadlines, setpoints_.load(),
      setpoints_other_.load(), c.setpoint_timeouts);
}

}  // namespace rover::sim_app
