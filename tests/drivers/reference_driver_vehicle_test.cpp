// The reference driver (drivers/reference, on its stand-in hardware) as rover-vehicle's
// plant (--plant dds), with the test commander driving: the vehicle drives on the
// driver's frames; when the driver stops, the vehicle's plant goes unhealthy and it
// commands zero wheels; when the vehicle dies, the driver's own watchdog brakes.
#include <gtest/gtest.h>

#include <signal.h>

#include <mutex>

#include "rover/hw/wire.hpp"
#include "rover_msgsPubSubTypes.h"
#include "stack_test.hpp"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;

class ReferenceDriverWithVehicle : public StackTest {
 protected:
  void StartStack() {
    auto reader = dds::Reader<msg::SensorFramePubSubType>::Create(
        *participant_, topics::kSensors, [this](const msg::SensorFrame& f, const dds::SampleMeta&) {
          std::lock_guard<std::mutex> lock(mutex_);
          latest_ = hw::FromWire(f);
        });
    ASSERT_TRUE(reader.ok()) << reader.status().message();
    frames_ = std::move(reader).value();
    driver_ = Process::Start({ROVER_REFERENCE_DRIVER_BIN, "--domain", D()});
    vehicle_ = Process::Start(Vehicle({"--plant", "dds"}));
    commander_ = Process::Start({ROVER_TEST_COMMANDER_BIN, "--domain", D(), "--vx", "0.3"});
    ASSERT_TRUE(driver_ && vehicle_ && commander_);
    ASSERT_TRUE(WaitDriving(*monitor_, 30s)) << vehicle_->LogTail() << driver_->LogTail();
    ASSERT_TRUE(WaitUntil([&] { return LatestWheelRate() > 1.0; }, 5s)) << driver_->LogTail();
  }
  /// The largest wheel rate of the newest frame (the stand-in's wheels turn at the setpoint).
  double LatestWheelRate() {
    std::lock_guard<std::mutex> lock(mutex_);
    double largest = 0.0;
    for (const double rate : latest_.wheels.rate_radps) largest = std::max(largest, std::abs(rate));
    return largest;
  }
  std::string Logs() const {
    return "--- vehicle\n" + vehicle_->LogTail() + "\n--- driver\n" + driver_->LogTail();
  }

  std::mutex mutex_;
  hw::SensorFrame latest_;
  std::unique_ptr<dds::Reader<msg::SensorFramePubSubType>> frames_;
  std::unique_ptr<Process> driver_, vehicle_, commander_;
};

TEST_F(ReferenceDriverWithVehicle, VehicleDrivesOnItsFramesAndStopsWhenTheDriverStops) {
  StartStack();
  if (HasFatalFailure()) return;
  driver_->Signal(SIGTERM);
  ExpectExit(*driver_, 0, 10s, "rover-reference-driver");
  // No frames: the vehicle's plant is unhealthy, it commands zero wheels (fail safe) while
  // the operator's commands still come.
  EXPECT_TRUE(WaitUntil(
      [&] {
        msg::VehicleState s;
        return monitor_->HasLatest(&s) && MaxAbsWheelCommand(s) == 0.0;
      },
      5s))
      << Logs();
  EXPECT_TRUE(commander_->Running());
}

TEST_F(ReferenceDriverWithVehicle, DriverBrakesOnItsOwnWhenTheVehicleDies) {
  StartStack();
  if (HasFatalFailure()) return;
  vehicle_->Signal(SIGKILL);  // no zero setpoint on the way out: only the driver can stop
  const int64_t killed_ns = SystemClock::Instance().MonotonicNs();
  ASSERT_TRUE(WaitUntil([&] { return LatestWheelRate() == 0.0; }, 3s)) << Logs();
  // The driver's 0.2 s watchdog, a frame period, and slack for a loaded machine.
  EXPECT_LT(NsToS(SystemClock::Instance().MonotonicNs() - killed_ns), 1.0);
  driver_->Signal(SIGINT);
  ExpectExit(*driver_, 0, 10s, "rover-reference-driver");
  EXPECT_NE(ReadFile(driver_->log_path()).find("1 watchdog timeouts"), std::string::npos) << Logs();
}

}  // namespace
}  // namespace rover::testing
