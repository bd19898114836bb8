#include "rover/sim/sim_plant.hpp"

#include <algorithm>
#include <cmath>

namespace rover::sim {

SimPlant::SimPlant(SimOptions options, double loop_rate_hz, double sensor_rate_hz)
    : sim_(std::move(options)),
      substeps_(std::max(1, static_cast<int>(std::lround(sensor_rate_hz / loop_rate_hz)))) {
  pending_.reserve(static_cast<std::size_t>(substeps_) * 4);
}

void SimPlant::Apply(const model::WheelRates& wheel_rates_radps, bool enable, double dt_s) {
  const model::WheelRates rates = enable ? wheel_rates_radps : model::WheelRates::Zero();
  const double sub_dt = dt_s / substeps_;
  for (int k = 0; k < substeps_; ++k) {
    if (sim_.Step(rates, sub_dt) == StepStatus::kOk) pending_.push_back(sim_.LatestSensors());
  }
}

void SimPlant::TakeSensorFrames(std::vector<hw::SensorFrame>* frames) {
  frames->insert(frames->end(), pending_.begin(), pending_.end());
  pending_.clear();
}

}  // namespace rover::sim
