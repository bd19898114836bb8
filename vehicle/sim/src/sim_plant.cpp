#include "rover/sim/sim_plant.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>

namespace rover::sim {

SimPlant::SimPlant(SimOptions options, double loop_rate_hz, double sensor_rate_hz,
                   const DrivetrainOptions& drivetrain)
    : sim_(std::move(options)),
      drivetrain_(drivetrain),
      substeps_(std::max(1, static_cast<int>(std::lround(sensor_rate_hz / loop_rate_hz)))) {
  pending_.reserve(static_cast<std::size_t>(substeps_) * 4);
}

Status SimPlant::Apply(const model::WheelRates& wheel_rates_radps, bool enable, double dt_s) {
  if (dt_s == 0.0) return Status::Ok();  // a setpoint with no plant time: nothing moves
  const double sub_dt = dt_s / substeps_;
  if (!(sub_dt > 0.0 && sub_dt <= 1.0)) {
    return Status(StatusCode::kInvalidArgument, "simulator: a step needs 0 < dt <= 1 s");
  }
  for (int k = 0; k < substeps_; ++k) {
    // The encoders measure the motors' actual rates, never the setpoint.
    const model::WheelRates& actual = drivetrain_.Step(wheel_rates_radps, enable, sub_dt);
    if (sim_.Step(actual, sub_dt) != StepStatus::kOk) {
      return Status(StatusCode::kInvalidArgument, "simulator: a step needs 0 < dt <= 1 s");
    }
    hw::SensorFrame frame = sim_.LatestSensors();
    frame.seq = ++seq_;
    pending_.push_back(frame);
    std::lock_guard<PiMutex> lock(history_mutex_);
    const std::size_t slot = seq_ % kTruthHistory;
    history_[slot] = sim_.Truth();
    history_seq_[slot] = seq_;
  }
  return Status::Ok();
}

void SimPlant::TakeSensorFrames(std::vector<hw::SensorFrame>* frames) {
  frames->insert(frames->end(), pending_.begin(), pending_.end());
  pending_.clear();
}

bool SimPlant::TruthOfFrame(uint64_t seq, GroundTruth* out) const {
  std::lock_guard<PiMutex> lock(history_mutex_);
  const std::size_t slot = seq % kTruthHistory;
  if (seq == 0 || history_seq_[slot] != seq) return false;
  *out = history_[slot];
  return true;
}

}  // namespace rover::sim
