#pragma once
// The built-in simulator as an adapter of the plant contract (rover/hw/plant.hpp):
// each control period is split into substeps at the sensor rate, each producing one
// sensor frame (seq +1 each). The setpoint reaches the wheels through the same motor
// model as in rover-sim (Drivetrain), so the in-process plant and the simulator behind
// the drivers are one plant. Always healthy. Its ground truth is there for tests,
// `--estimator truth` and rt/rover/sim/truth: the truth of the current instant
// (Truth()) and, for the last kTruthHistory frames, the truth at each frame's instant
// (TruthOfFrame), which another thread may read.
#include <array>
#include <cstdint>
#include <vector>

#include "rover/common/pi_mutex.hpp"
#include "rover/hw/plant.hpp"
#include "rover/sim/drivetrain.hpp"
#include "rover/sim/simulator.hpp"

namespace rover::sim {

class SimPlant final : public hw::Plant {
 public:
  /// Frames whose truth TruthOfFrame keeps: 0.32 s at 200 Hz, longer than a state
  /// thread that runs a state behind ever lags.
  static constexpr std::size_t kTruthHistory = 64;

  SimPlant(SimOptions options, double loop_rate_hz, double sensor_rate_hz,
           const DrivetrainOptions& drivetrain = {});
  /// kInvalidArgument for a bad dt_s (nothing stepped).
  Status Apply(const model::WheelRates& wheel_rates_radps, bool enable, double dt_s) override;
  void TakeSensorFrames(std::vector<hw::SensorFrame>* frames) override;
  [[nodiscard]] hw::Health CheckHealth() const override { return hw::Health::Ok(); }
  [[nodiscard]] const char* Kind() const override { return "sim"; }
  [[nodiscard]] const GroundTruth* Truth() const { return &sim_.Truth(); }
  [[nodiscard]] const Simulator& simulator() const { return sim_; }
  /// The truth at the instant of frame `seq`, if it is among the last kTruthHistory
  /// frames. Any thread (a short priority-inheriting lock; no allocation).
  [[nodiscard]] bool TruthOfFrame(uint64_t seq, GroundTruth* out) const;

 private:
  Simulator sim_;
  Drivetrain drivetrain_;
  int substeps_;
  std::vector<hw::SensorFrame> pending_;
  uint64_t seq_ = 0;
  mutable PiMutex history_mutex_;
  std::array<GroundTruth, kTruthHistory> history_{};
  std::array<uint64_t, kTruthHistory> history_seq_{};
};

}  // namespace rover::sim
