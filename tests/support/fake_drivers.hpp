#pragma once
// The vehicle's drivers played by a test or benchmark process, for rover-vehicle
// --plant dds: sensor frames on rt/rover/sensors at a fixed rate (IMUs level at rest,
// joint encoders valid, wheel rates echoing the last setpoint) and every setpoint on
// rt/rover/wheel_cmd handed to a callback as it arrives.
#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "rover/common/clock.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::testing {

class FakeDrivers {
 public:
  /// Called on the DDS thread with each setpoint and its arrival (monotonic ns).
  using SetpointCallback = std::function<void(const msg::WheelCommand&, int64_t received_ns)>;
  /// Called on the drivers' thread right before each frame is written (its seq, monotonic ns).
  using FrameCallback = std::function<void(uint64_t seq, int64_t sent_ns)>;

  FakeDrivers(dds::Participant& participant, SetpointCallback on_setpoint, double frame_rate_hz = 200.0,
              FrameCallback on_frame = nullptr)
      : on_setpoint_(std::move(on_setpoint)), on_frame_(std::move(on_frame)), frame_rate_hz_(frame_rate_hz) {
    auto reader = dds::Reader<msg::WheelCommandPubSubType>::Create(
        participant, topics::kWheelCmd, [this](const msg::WheelCommand& w, const dds::SampleMeta&) {
          const int64_t now = SystemClock::Instance().MonotonicNs();
          {
            std::lock_guard<std::mutex> lock(mutex_);
            echo_ = w.wheel_rate_radps();
          }
          if (on_setpoint_) on_setpoint_(w, now);
        });
    if (!reader.ok()) {
      error_ = reader.status().message();
      return;
    }
    reader_ = std::move(reader).value();
    auto writer = dds::Writer<msg::SensorFramePubSubType>::Create(participant, topics::kSensors);
    if (!writer.ok()) {
      error_ = writer.status().message();
      return;
    }
    writer_ = std::move(writer).value();
    thread_ = std::thread([this] { Run(); });
  }
  ~FakeDrivers() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  FakeDrivers(const FakeDrivers&) = delete;
  FakeDrivers& operator=(const FakeDrivers&) = delete;

  [[nodiscard]] bool ok() const { return writer_ != nullptr; }
  [[nodiscard]] const std::string& error() const { return error_; }

 private:
  void Run() {
    const auto& clock = SystemClock::Instance();
    msg::SensorFrame f;
    f.vehicle_id("rover1");
    for (auto* imu : {&f.imu_body(), &f.imu_front(), &f.imu_rear()}) {
      imu->valid(true);
      imu->accel_mps2().z(9.8);
    }
    f.wheels_valid(true);
    f.joint_encoders_valid({true, true});
    uint64_t seq = 0;
    int64_t next = clock.MonotonicNs();
    while (!stop_.load()) {
      f.seq(++seq);
      f.stamp_ns(clock.WallNs());
      {
        std::lock_guard<std::mutex> lock(mutex_);
        f.wheel_rate_radps(echo_);
      }
      if (on_frame_) on_frame_(seq, clock.MonotonicNs());
      writer_->Write(f);
      next += SToNs(1.0 / frame_rate_hz_);
      SleepUntilMonotonicNs(next);
    }
  }

  SetpointCallback on_setpoint_;
  FrameCallback on_frame_;
  double frame_rate_hz_;
  std::string error_;
  std::mutex mutex_;
  std::array<double, 6> echo_{};
  std::atomic<bool> stop_{false};
  std::unique_ptr<dds::Writer<msg::SensorFramePubSubType>> writer_;
  std::unique_ptr<dds::Reader<msg::WheelCommandPubSubType>> reader_;  // after the writer: goes first
  std::thread thread_;
};

}  // namespace rover::testing
