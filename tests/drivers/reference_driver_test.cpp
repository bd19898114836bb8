// The reference driver process (drivers/reference) on a private domain, with this test
// as the vehicle: a reader of rt/rover/sensors and a writer of rt/rover/wheel_cmd. The
// frames come at the driver's rate with seq +1 and stamps taken on the wall clock; the
// stand-in wheels follow an enabled setpoint for this vehicle only, and brake to zero
// when the setpoints stop (the driver's own 0.2 s watchdog) or say enable = false.
#include <gtest/gtest.h>

#include <signal.h>

#include <array>
#include <cmath>
#include <mutex>
#include <vector>

#include "process.hpp"
#include "rover/common/clock.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/hw/wire.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;

struct ReceivedFrame {
  hw::SensorFrame frame;
  std::string vehicle_id;
  int64_t received_wall_ns = 0;
};

class ReferenceDriverTest : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = FreshDomainId();
    dds::ParticipantOptions options;
    options.domain_id = domain_;
    options.name = "reference_driver_test";
    auto participant = dds::Participant::Create(options);
    ASSERT_TRUE(participant.ok()) << participant.status().message();
    participant_ = std::move(participant).value();
    auto reader = dds::Reader<msg::SensorFramePubSubType>::Create(
        *participant_, topics::kSensors, [this](const msg::SensorFrame& f, const dds::SampleMeta&) {
          std::lock_guard<std::mutex> lock(mutex_);
          frames_.push_back({hw::FromWire(f), f.vehicle_id(), SystemClock::Instance().WallNs()});
        });
    ASSERT_TRUE(reader.ok()) << reader.status().message();
    frames_reader_ = std::move(reader).value();
    auto writer = dds::Writer<msg::WheelCommandPubSubType>::Create(*participant_, topics::kWheelCmd);
    ASSERT_TRUE(writer.ok()) << writer.status().message();
    setpoints_ = std::move(writer).value();
    driver_ = Process::Start({ROVER_REFERENCE_DRIVER_BIN, "--domain", std::to_string(domain_), "--vehicle-id",
                              "rover1", "--rate", "200"});
    ASSERT_TRUE(driver_);
  }

  std::size_t FrameCount() {
    std::lock_guard<std::mutex> lock(mutex_);
    return frames_.size();
  }
  std::vector<ReceivedFrame> Frames() {
    std::lock_guard<std::mutex> lock(mutex_);
    return frames_;
  }
  bool WaitForFrames(std::size_t more, std::chrono::milliseconds timeout) {
    const std::size_t target = FrameCount() + more;
    return WaitUntil([&] { return FrameCount() >= target; }, timeout);
  }

  /// Setpoints at the vehicle's 100 Hz for `duration`.
  void SendSetpoints(const std::string& vehicle_id, bool enable, double rate_radps,
                     std::chrono::milliseconds duration) {
    const auto& clock = SystemClock::Instance();
    msg::WheelCommand c;
    c.vehicle_id(vehicle_id);
    c.enable(enable);
    c.wheel_rate_radps({rate_radps, -rate_radps, rate_radps, -rate_radps, rate_radps, -rate_radps});
    const int64_t end_ns = clock.MonotonicNs() + duration.count() * 1'000'000;
    int64_t next_ns = clock.MonotonicNs();
    while (clock.MonotonicNs() < end_ns) {
      c.seq(++seq_);
      c.stamp_ns(clock.WallNs());
      setpoints_->Write(c);
      next_ns += SToNs(0.01);
      SleepUntilMonotonicNs(next_ns);
    }
  }

  /// The driver stops cleanly on SIGINT: exit 0, its counters logged.
  void StopDriver() {
    driver_->Signal(SIGINT);
    const auto code = driver_->Wait(10s);
    ASSERT_TRUE(code.has_value()) << driver_->LogTail();
    EXPECT_EQ(*code, 0) << driver_->LogTail();
    EXPECT_NE(ReadFile(driver_->log_path()).find("stopped:"), std::string::npos) << driver_->LogTail();
  }

  int domain_ = 0;
  uint64_t seq_ = 0;
  std::unique_ptr<dds::Participant> participant_;
  std::mutex mutex_;
  std::vector<ReceivedFrame> frames_;
  std::unique_ptr<dds::Reader<msg::SensorFramePubSubType>> frames_reader_;
  std::unique_ptr<dds::Writer<msg::WheelCommandPubSubType>> setpoints_;
  std::unique_ptr<Process> driver_;  // last: stopped before the endpoints go
};

TEST_F(ReferenceDriverTest, FramesComeAtTheRateWithSeqPlusOneAndSampleStamps) {
  ASSERT_TRUE(WaitForFrames(1, 20s)) << driver_->LogTail();
  ASSERT_TRUE(WaitForFrames(400, 10s)) << driver_->LogTail();
  const std::vector<ReceivedFrame> frames = Frames();
  std::size_t plus_one = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const ReceivedFrame& r = frames[i];
    const hw::SensorFrame& f = r.frame;
    ASSERT_EQ(r.vehicle_id, "rover1");
    // Sampled before it was received, on the same (wall) clock, and not long before.
    ASSERT_LE(SToNs(f.stamp_s), r.received_wall_ns + 1'000'000) << "frame " << i;
    ASSERT_GT(SToNs(f.stamp_s), r.received_wall_ns - 1'000'000'000) << "frame " << i;
    // The stand-in's devices: level IMUs at rest, wheels read, no joint encoders fitted.
    for (const hw::ImuSample* imu : {&f.body_imu, &f.front_imu, &f.rear_imu}) {
      ASSERT_TRUE(imu->valid);
      ASSERT_NEAR(imu->accel_mps2.z(), 9.80665, 1e-9);
      ASSERT_EQ(imu->gyro_radps.norm(), 0.0);
    }
    ASSERT_TRUE(f.wheels.valid);
    ASSERT_FALSE(f.front_joints.valid);
    ASSERT_FALSE(f.rear_joints.valid);
    if (i == 0) continue;
    const hw::SensorFrame& previous = frames[i - 1].frame;
    ASSERT_GT(f.seq, previous.seq) << "frame " << i;
    ASSERT_GT(f.stamp_s, previous.stamp_s) << "frame " << i;
    if (f.seq == previous.seq + 1) ++plus_one;
  }
  // A reliable topic: (nearly) every frame arrives; a gap is a lost frame, never a skipped seq.
  EXPECT_GE(plus_one * 100, (frames.size() - 1) * 98);
  // 200 Hz by the driver's own stamps (a loaded machine delays single frames).
  const double span_s = frames.back().frame.stamp_s - frames.front().frame.stamp_s;
  const double rate_hz = static_cast<double>(frames.size() - 1) / span_s;
  EXPECT_NEAR(rate_hz, 200.0, 20.0);
  StopDriver();
}

TEST_F(ReferenceDriverTest, WheelsFollowThisVehiclesSetpointsAndBrakeWhenTheyStop) {
  ASSERT_TRUE(WaitForFrames(1, 20s)) << driver_->LogTail();
  ASSERT_TRUE(setpoints_->WaitForReaders(1, 20s)) << driver_->LogTail();
  const auto latest = [&] { return Frames().back().frame; };
  const auto stopped = [&] {
    const hw::SensorFrame f = latest();
    for (const double rate : f.wheels.rate_radps) {
      if (rate != 0.0) return false;
    }
    return true;
  };
  ASSERT_TRUE(stopped());

  // Another vehicle's setpoints are not ours.
  SendSetpoints("rover2", true, 3.0, 500ms);
  ASSERT_TRUE(WaitForFrames(10, 5s));
  EXPECT_TRUE(stopped());

  // Ours are followed, and the wheels turn (accumulated angles).
  SendSetpoints("rover1", true, 2.0, 300ms);
  const double angle_before = latest().wheels.angle_rad[0];
  SendSetpoints("rover1", true, 2.0, 700ms);
  const hw::SensorFrame following = latest();
  EXPECT_EQ(following.wheels.rate_radps[0], 2.0);
  EXPECT_EQ(following.wheels.rate_radps[5], -2.0);
  EXPECT_NEAR(following.wheels.angle_rad[0] - angle_before, 2.0 * 0.7, 0.3);

  // The setpoints stop: the watchdog brakes after 0.2 s, not before.
  const double last_setpoint_s = NsToS(SystemClock::Instance().WallNs());
  ASSERT_TRUE(WaitUntil(stopped, 3s)) << driver_->LogTail();
  double braked_after_s = -1.0;
  for (const ReceivedFrame& r : Frames()) {
    if (r.frame.stamp_s < last_setpoint_s) continue;
    if (r.frame.wheels.rate_radps[0] == 0.0) {
      braked_after_s = r.frame.stamp_s - last_setpoint_s;
      break;
    }
  }
  EXPECT_GT(braked_after_s, 0.15);
  EXPECT_LT(braked_after_s, 0.6);  // 0.2 s and a period, with slack for a loaded machine

  // enable = false brakes at once whatever the rates say.
  SendSetpoints("rover1", true, 1.0, 300ms);
  ASSERT_FALSE(stopped());
  SendSetpoints("rover1", false, 1.0, 100ms);
  EXPECT_TRUE(stopped());
  StopDriver();
  EXPECT_NE(ReadFile(driver_->log_path()).find("1 watchdog timeouts"), std::string::npos)
      << driver_->LogTail();
}

}  // namespace
}  // namespace rover::testing
