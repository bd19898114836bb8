#include "rover/sim_plant/truth_source.hpp"

namespace rover::sim_plant {

void TruthConfigurationSource::Update(const hw::SensorFrame& /*frame*/) {
  if (truth_ == nullptr) return;
  estimate_.config = truth_->config;
  auto fill = [](const model::EndPodAngles& a, bool contact, vehicle::PodEstimate* p) {
    p->alpha_rad = a.alpha_rad;
    p->beta_rad = a.beta_rad;
    p->gamma_rad = a.gamma_rad;
    p->in_contact = contact;
    p->covariance.fill(0.0);
  };
  fill(truth_->config.front, truth_->in_contact[1], &estimate_.front);
  fill(truth_->config.rear, truth_->in_contact[2], &estimate_.rear);
  estimate_.valid = true;
}

}  // namespace rover::sim_plant
