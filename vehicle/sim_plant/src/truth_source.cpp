#include "rover/sim_plant/truth_source.hpp"

#include <Eigen/Geometry>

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
  // The body's attitude and the velocity of O in the level heading frame, as the
  // estimator gives them: what the odometry and the terrain memory integrate.
  estimate_.body_pitch_rad = truth_->pitch_rad;
  estimate_.body_roll_rad = truth_->roll_rad;
  const Eigen::Vector3d v_H = sim::VelocityOfOInLevelHeading(*truth_);
  estimate_.v_O_H_mps = {v_H.x(), v_H.z()};
  estimate_.velocity_valid = true;
  estimate_.w_B_radps = truth_->w_WB_B;
  estimate_.body_rate_valid = true;
  estimate_.valid = true;
}

}  // namespace rover::sim_plant
