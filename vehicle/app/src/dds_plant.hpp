#pragma once
// Real drivers as the plant (an adapter of rover/hw/plant.hpp): wheel setpoints out on
// rt/rover/wheel_cmd, sensor frames in on rt/rover/sensors. Stale sensor data makes
// the plant unhealthy, which stops the vehicle (fail safe).
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "rover/common/clock.hpp"
#include "rover/common/pi_mutex.hpp"
#include "rover/common/status.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/hw/plant.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::vehicle {

class DdsPlant final : public hw::Plant {
 public:
  /// kUnavailable naming the topic when the endpoints cannot be created.
  static Result<std::unique_ptr<DdsPlant>> Create(dds::Participant& participant,
                                                  const std::string& vehicle_id, double sensor_timeout_s,
                                                  const Clock& clock);
  void Apply(const model::WheelRates& wheel_rates_radps, bool enable, double dt_s) override;
  void TakeSensorFrames(std::vector<hw::SensorFrame>* frames) override;
  [[nodiscard]] hw::Health CheckHealth() const override;
  [[nodiscard]] const char* Kind() const override { return "dds"; }
  [[nodiscard]] bool TakesSetpointsBetweenCycles() const override { return true; }

 private:
  DdsPlant(std::string vehicle_id, double sensor_timeout_s, const Clock& clock)
      : vehicle_id_(std::move(vehicle_id)), sensor_timeout_s_(sensor_timeout_s), clock_(clock) {}

  std::string vehicle_id_;
  double sensor_timeout_s_;
  const Clock& clock_;
  std::unique_ptr<dds::Writer<msg::WheelCommandPubSubType>> writer_;
  std::unique_ptr<dds::Reader<msg::SensorFramePubSubType>> reader_;
  // Shared with the DDS listener thread; priority inheritance for a SCHED_FIFO loop.
  mutable rover::PiMutex mutex_;
  std::vector<hw::SensorFrame> pending_;
  int64_t last_frame_mono_ns_ = -1;
  uint64_t seq_ = 0;
  msg::WheelCommand command_;
};

}  // namespace rover::vehicle
