// The DDS plant (vehicle/app/src/dds_plant.hpp) against a test's own drivers on a private
// domain: only the vehicle's own, well-formed frames reach the estimator, each with a
// dt from the stamps; everything else is counted; setpoints carry no NaN.
#include "dds_plant.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <thread>

#include "rover/hw/wire.hpp"
#include "process.hpp"
#include "rover/idl/topics.hpp"

namespace rover::vehicle {
namespace {

class DdsPlantTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dds::ParticipantOptions options;
    options.domain_id = rover::testing::FreshDomainId();
    options.name = "dds_plant_test";
    auto participant = dds::Participant::Create(options);
    ASSERT_TRUE(participant.ok()) << participant.status().message();
    participant_ = std::move(participant).value();
    auto plant = DdsPlant::Create(*participant_, "rover1", 0.1, FrameGateOptions{}, SystemClock::Instance());
    ASSERT_TRUE(plant.ok()) << plant.status().message();
    plant_ = std::move(plant).value();
    auto writer = dds::Writer<msg::SensorFramePubSubType>::Create(*participant_, topics::kSensors);
    ASSERT_TRUE(writer.ok());
    writer_ = std::move(writer).value();
    auto reader = dds::Reader<msg::WheelCommandPubSubType>::Create(
        *participant_, topics::kWheelCmd, [this](const msg::WheelCommand& w, const dds::SampleMeta&) {
          std::lock_guard<std::mutex> lock(mutex_);
          setpoints_.push_back(w);
        });
    ASSERT_TRUE(reader.ok());
    reader_ = std::move(reader).value();
  }

  void Send(const std::string& vehicle_id, uint64_t seq, double stamp_s, bool nan = false) {
    hw::SensorFrame f;
    f.seq = seq;
    f.stamp_s = stamp_s;
    f.body_imu = {true, {0, 0, 0}, {0, 0, 9.81}};
    f.front_imu = f.rear_imu = f.body_imu;
    f.wheels.valid = true;
    if (nan) f.body_imu.gyro_radps.x() = std::numeric_limits<double>::quiet_NaN();
    msg::SensorFrame wire;
    hw::ToWire(f, vehicle_id, &wire);
    writer_->Write(wire);
  }

  // Waits until the plant has accepted, rejected or ignored `total` frames.
  void WaitFor(uint64_t total) {
    for (int i = 0; i < 300; ++i) {
      const auto c = plant_->counters();
      if (c.gate.accepted + c.gate.rejected_nonfinite + c.gate.rejected_old_seq + c.other_vehicle >= total) {
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<DdsPlant> plant_;
  std::unique_ptr<dds::Writer<msg::SensorFramePubSubType>> writer_;
  std::unique_ptr<dds::Reader<msg::WheelCommandPubSubType>> reader_;
  std::mutex mutex_;
  std::vector<msg::WheelCommand> setpoints_;
};

TEST_F(DdsPlantTest, OnlyTheVehiclesOwnWellFormedFramesReachTheEstimator) {
  EXPECT_FALSE(plant_->CheckHealth().ok);  // no frame yet
  const double t0 = 1766393621.0;
  // Reliable writer and reader on one participant: the frames arrive in order.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // discovery
  Send("rover1", 1, t0);
  Send("rover2", 2, t0 + 0.005);        // another vehicle's
  Send("rover1", 2, t0 + 0.005, true);  // NaN in the body gyro
  Send("rover1", 3, t0 + 0.010);
  Send("rover1", 3, t0 + 0.010);  // duplicate
  Send("rover1", 5, t0 + 0.020);  // seq 4 lost
  WaitFor(6);
  std::vector<hw::SensorFrame> frames;
  plant_->TakeSensorFrames(&frames);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].seq, 1u);
  EXPECT_EQ(frames[0].dt_s, 0.0);
  EXPECT_EQ(frames[1].seq, 3u);
  EXPECT_NEAR(frames[1].dt_s, 0.010, 1e-6);
  EXPECT_EQ(frames[2].seq, 5u);
  EXPECT_NEAR(frames[2].dt_s, 0.010, 1e-6);
  for (const auto& f : frames) EXPECT_TRUE(f.body_imu.gyro_radps.allFinite());
  const auto c = plant_->counters();
  EXPECT_EQ(c.other_vehicle, 1u);
  EXPECT_EQ(c.gate.rejected_nonfinite, 1u);
  EXPECT_EQ(c.gate.rejected_old_seq, 1u);
  EXPECT_EQ(c.gate.missed, 2u);  // seq 2 (rejected) and 4 (lost)
  EXPECT_TRUE(plant_->CheckHealth().ok);
  std::vector<std::pair<std::string, std::string>> values;
  plant_->AddDiagnostics(&values);
  EXPECT_EQ(values.front().first, "plant_frames_accepted");
  EXPECT_EQ(values.front().second, "3");
  // Silence for longer than the sensor timeout: unhealthy, the vehicle stops.
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  EXPECT_FALSE(plant_->CheckHealth().ok);
}

TEST_F(DdsPlantTest, FramesTheLoopDidNotTakeInTimeLeaveTheNextNotContinuous) {
  // The vehicle's loop stalled: more frames came than the plant keeps. The oldest go, and
  // the first frame kept, whose dt the gate took from a dropped one, is not continuous.
  const double t0 = 1766393621.0;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // discovery
  const uint64_t n = DdsPlant::kMaxPending + 10;
  for (uint64_t k = 1; k <= n; ++k) Send("rover1", k, t0 + 0.005 * static_cast<double>(k));
  WaitFor(n);
  std::vector<hw::SensorFrame> frames;
  plant_->TakeSensorFrames(&frames);
  ASSERT_EQ(frames.size(), DdsPlant::kMaxPending);
  EXPECT_EQ(plant_->counters().overflowed, 10u);
  EXPECT_EQ(frames.front().seq, 11u);
  EXPECT_FALSE(frames.front().continuous) << "frames 1-10 were never estimated";
  for (std::size_t i = 1; i < frames.size(); ++i) EXPECT_TRUE(frames[i].continuous) << frames[i].seq;
}

TEST_F(DdsPlantTest, ANonFiniteSetpointReachesTheDriversAsABrake) {
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // discovery
  model::WheelRates rates = model::WheelRates::Constant(1.0);
  EXPECT_TRUE(plant_->Apply(rates, true, 0.01).ok());
  rates[2] = std::numeric_limits<double>::quiet_NaN();
  const Status refused = plant_->Apply(rates, true, 0.01);
  EXPECT_FALSE(refused.ok());
  for (int i = 0; i < 100; ++i) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (setpoints_.size() >= 2) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  ASSERT_GE(setpoints_.size(), 2u);
  const msg::WheelCommand& last = setpoints_.back();
  EXPECT_FALSE(last.enable());
  for (double r : last.wheel_rate_radps()) EXPECT_EQ(r, 0.0);
  EXPECT_EQ(plant_->counters().nonfinite_setpoints, 1u);
}

}  // namespace
}  // namespace rover::vehicle
