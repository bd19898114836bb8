#pragma once
// Real drivers as the plant (an adapter of rover/hw/plant.hpp, docs/DRIVERS.md): wheel
// setpoints out on rt/rover/wheel_cmd, sensor frames in on rt/rover/sensors. Every
// frame passes the FrameGate before it is queued for the estimator (frames for another
// vehicle are ignored, malformed ones rejected, each counted); no accepted frame for
// sensor_timeout_s makes the plant unhealthy, which stops the vehicle (fail safe).
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "rover/common/clock.hpp"
#include "rover/common/pi_mutex.hpp"
#include "rover/common/status.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/hw/plant.hpp"
#include "rover/vehicle/frame_gate.hpp"
#include "rover/vehicle/plant_registry.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::vehicle {

class DdsPlant final : public hw::Plant {
 public:
  /// Frames kept between two cycles; beyond, the oldest go (a stalled loop).
  static constexpr std::size_t kMaxPending = 64;

  /// kUnavailable naming the topic when the endpoints cannot be created.
  static Result<std::unique_ptr<DdsPlant>> Create(dds::Participant& participant,
                                                  const std::string& vehicle_id, double sensor_timeout_s,
                                                  FrameGateOptions gate, const Clock& clock);
  Status Apply(const model::WheelRates& wheel_rates_radps, bool enable, double dt_s) override;
  void TakeSensorFrames(std::vector<hw::SensorFrame>* frames) override;
  [[nodiscard]] hw::Health CheckHealth() const override;
  [[nodiscard]] const char* Kind() const override { return "dds"; }
  [[nodiscard]] bool TakesSetpointsBetweenCycles() const override { return true; }

  struct Counters {
    FrameGateCounters gate;
    uint64_t other_vehicle = 0;  ///< frames for another vehicle_id
    uint64_t overflowed = 0;     ///< accepted frames dropped because the loop did not take them
    uint64_t nonfinite_setpoints = 0;
  };
  [[nodiscard]] Counters counters() const;
  /// The counters as rt/rover/diagnostics values (plant_frames_*).
  void AddDiagnostics(std::vector<std::pair<std::string, std::string>>* values) const;

 private:
  DdsPlant(std::string vehicle_id, double sensor_timeout_s, FrameGateOptions gate, const Clock& clock)
      : vehicle_id_(std::move(vehicle_id)), sensor_timeout_s_(sensor_timeout_s), clock_(clock), gate_(gate) {}
  void OnFrame(const msg::SensorFrame& frame);

  std::string vehicle_id_;
  double sensor_timeout_s_;
  const Clock& clock_;
  std::unique_ptr<dds::Writer<msg::WheelCommandPubSubType>> writer_;
  std::unique_ptr<dds::Reader<msg::SensorFramePubSubType>> reader_;
  // Shared with the DDS listener thread; priority inheritance for a SCHED_FIFO loop.
  mutable rover::PiMutex mutex_;
  FrameGate gate_;
  Counters counters_;
  std::vector<hw::SensorFrame> pending_;
  int64_t last_frame_mono_ns_ = -1;
  uint64_t seq_ = 0;
  msg::WheelCommand command_;
};

/// The built-in plant "dds" (real drivers), with a tap that reports its counters.
Result<PlantSetup> MakeDdsPlant(const PlantContext& context);

}  // namespace rover::vehicle
