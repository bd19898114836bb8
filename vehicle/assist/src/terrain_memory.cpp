// The terrain memory (docs/ASSIST.md "Terrain memory").
#include "rover/assist/terrain_memory.hpp"

#include <cmath>

#include "sagittal.hpp"

namespace rover::assist {

SagittalPose PoseFromPitches(const model::Geometry& g, double body_pitch_rad, double front_pitch_rad,
                             double rear_pitch_rad) {
  SagittalPose pose;
  pose.pivot_m[0] = Eigen::Vector2d::Zero();
  pose.axle_m[0] = Pitched(body_pitch_rad, g.p_OC0_B);
  const double pitch[3] = {body_pitch_rad, front_pitch_rad, rear_pitch_rad};
  for (int j = model::kFrontPod; j <= model::kRearPod; ++j) {
    const model::EndPodGeometry& pod = g.end_pod(j);
    const auto k = static_cast<std::size_t>(j);
    pose.pivot_m[k] = Pitched(body_pitch_rad, pod.p_OJ_B);
    pose.axle_m[k] = pose.pivot_m[k] + Pitched(pitch[j], pod.p_JC_P);
  }
  return pose;
}

TerrainMemory::TerrainMemory(const model::Geometry& geometry, TerrainMemoryOptions options)
    : g_(geometry), options_(options) {}

void TerrainMemory::Reset() {
  head_ = 0;
  count_ = 0;
  p_O_ = Eigen::Vector2d::Zero();
  heading_rad_ = 0.0;
  travelled_m_ = 0.0;
  latest_ = EstimateSample{};
}

double TerrainMemory::SigmaM(std::size_t i) const {
  return options_.sigma_base_m + options_.sigma_per_m * std::abs(travelled_m_ - point(i).travelled_m);
}

void TerrainMemory::Append(const Eigen::Vector2d& p, double roll_rad) {
  const std::size_t slot = (head_ + count_) % kCapacity;
  ring_[slot] = TerrainPoint{p.x(), p.y(), roll_rad, heading_rad_, travelled_m_};
  if (count_ < kCapacity) {
    ++count_;
  } else {
    head_ = (head_ + 1) % kCapacity;  // the oldest point makes room
  }
}

void TerrainMemory::Update(const EstimateSample& s) {
  const bool finite = std::isfinite(s.dt_s) && std::isfinite(s.v_forward_mps) && std::isfinite(s.v_up_mps) &&
                      std::isfinite(s.yaw_rate_radps) && std::isfinite(s.body_pitch_rad) &&
                      std::isfinite(s.body_roll_rad) && std::isfinite(s.config.front.alpha_rad) &&
                      std::isfinite(s.config.rear.alpha_rad);
  if (!s.valid || !finite || s.dt_s < 0.0 || s.dt_s > 1.0) return;
  const bool first = !seeded();
  if (!first) {
    p_O_ += s.dt_s * Eigen::Vector2d(s.v_forward_mps, s.v_up_mps);
    heading_rad_ = WrapRad(heading_rad_ + s.dt_s * s.yaw_rate_radps);
    travelled_m_ += s.dt_s * std::abs(s.v_forward_mps);
  }
  latest_ = s;
  const SagittalPose pose = PoseFromPitches(g_, s.body_pitch_rad, s.body_pitch_rad + s.config.front.alpha_rad,
                                            s.body_pitch_rad + s.config.rear.alpha_rad);
  const double front_roll = s.body_roll_rad + s.config.front.beta_rad;
  if (first) {
    // Standing still, the memory knows the ground only under the three axles.
    Append(p_O_ + pose.axle_m[model::kRearPod], s.body_roll_rad + s.config.rear.beta_rad);
    Append(p_O_ + pose.axle_m[model::kCentralPod], s.body_roll_rad);
    Append(p_O_ + pose.axle_m[model::kFrontPod], front_roll);
    return;
  }
  // Only the leading axle traces, on the ground, driving forward: driving backward the
  // rear pod re-treads what the memory already holds.
  if (!s.in_contact[model::kFrontPod] || s.v_forward_mps <= 0.0) return;
  const Eigen::Vector2d p = p_O_ + pose.axle_m[model::kFrontPod];
  const TerrainPoint& last = point(count_ - 1);
  if ((p - Eigen::Vector2d(last.x_m, last.z_m)).norm() >= kSpacingM) Append(p, front_roll);
}

}  // namespace rover::assist
