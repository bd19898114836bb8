#include "driver.hpp"

#include <limits>
#include <utility>

#include "rover/common/clock.hpp"
#include "rover/common/log.hpp"
#include "rover/hw/wire.hpp"
#include "rover/idl/topics.hpp"

namespace rover::driver {
namespace {

/// Brakes the wheels when the loop ends, however it ends: a driver that stops must not
/// leave the last setpoint in the motor controllers.
class BrakeOnExit {
 public:
  explicit BrakeOnExit(HardwareInterface& hardware) : hardware_(hardware) {}
  ~BrakeOnExit() { hardware_.WriteWheelRates(WheelRates{}); }
  BrakeOnExit(const BrakeOnExit&) = delete;
  BrakeOnExit& operator=(const BrakeOnExit&) = delete;

 private:
  HardwareInterface& hardware_;
};

}  // namespace

Driver::Driver(HardwareInterface& hardware, const DriverOptions& options)
    : hardware_(hardware), options_(options), watchdog_(SToNs(options.setpoint_timeout_s)) {}

Result<std::unique_ptr<Driver>> Driver::Create(dds::Participant& participant, HardwareInterface& hardware,
                                               const DriverOptions& options) {
  std::unique_ptr<Driver> self(new Driver(hardware, options));
  // Names and QoS from the one topic table, so the vehicle's endpoints match.
  ROVER_ASSIGN_OR_RETURN(self->frames_,
                         dds::Writer<msg::SensorFramePubSubType>::Create(participant, topics::kSensors));
  Driver* driver = self.get();
  ROVER_ASSIGN_OR_RETURN(
      self->setpoints_,
      dds::Reader<msg::WheelCommandPubSubType>::Create(
          participant, topics::kWheelCmd, [driver](const msg::WheelCommand& command, const dds::SampleMeta&) {
            driver->OnSetpoint(command);
          }));
  return Result<std::unique_ptr<Driver>>(std::move(self));
}

void Driver::OnSetpoint(const msg::WheelCommand& command) {
  // Taken at arrival: the watchdog measures silence on this machine's clock.
  const int64_t received_ns = SystemClock::Instance().MonotonicNs();
  std::lock_guard<std::mutex> lock(mutex_);
  if (command.vehicle_id() != options_.vehicle_id) {
    ++counters_.setpoints_other_vehicle;
    return;
  }
  if (watchdog_.Accept(hw::FromWire(command), received_ns)) {
    ++counters_.setpoints_accepted;
  } else {
    ++counters_.setpoints_rejected;
  }
}

void Driver::PublishFrame() {
  frame_ = hw::SensorFrame{};  // every device invalid until Read says it was read
  // The stamp is the sample time, taken right before the devices are read, on the wall
  // clock (ns since the epoch on the wire): never the time of the write, which DDS and
  // scheduling delay by a varying amount.
  frame_.stamp_s = NsToS(SystemClock::Instance().WallNs());
  frame_.seq = ++seq_;  // +1 per frame: the vehicle counts gaps and rejects repeats
  hardware_.Read(&frame_);
  hw::ToWire(frame_, options_.vehicle_id, &wire_);
  const bool written = frames_->Write(wire_);
  std::lock_guard<std::mutex> lock(mutex_);
  ++(written ? counters_.frames_published : counters_.frames_not_written);
}

void Driver::CommandWheels() {
  WheelRates rates{};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    rates = watchdog_.RatesAt(SystemClock::Instance().MonotonicNs());
    if (watchdog_.timeouts() > counters_.watchdog_timeouts) {
      ROVER_LOG_WARN("no wheel setpoint for {} s: braking to zero", options_.setpoint_timeout_s);
    }
    counters_.watchdog_timeouts = watchdog_.timeouts();
  }
  hardware_.WriteWheelRates(rates);
}

void Driver::Run(const std::atomic<bool>& stop) {
  const auto& clock = SystemClock::Instance();
  const int64_t period_ns = SToNs(1.0 / options_.rate_hz);
  const int64_t start_ns = clock.MonotonicNs();
  const int64_t end_ns =
      options_.duration_s > 0.0 ? start_ns + SToNs(options_.duration_s) : std::numeric_limits<int64_t>::max();
  BrakeOnExit brake(hardware_);
  int64_t next_ns = start_ns;
  while (!stop.load() && clock.MonotonicNs() < end_ns) {
    PublishFrame();
    CommandWheels();
    next_ns += period_ns;
    const int64_t now_ns = clock.MonotonicNs();
    if (now_ns > next_ns) {
      // Late (descheduled): start again from now rather than publish a burst of frames
      // sampled at almost the same instant; the stamps show the longer interval.
      next_ns = now_ns;
      std::lock_guard<std::mutex> lock(mutex_);
      ++counters_.late_periods;
    }
    SleepUntilMonotonicNs(next_ns);  // absolute deadlines: no drift; returns early on a signal
  }
}

DriverCounters Driver::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

}  // namespace rover::driver
