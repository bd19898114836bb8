// rt/rover/prediction from the assistance's prediction (docs/ASSIST.md).
#include <cmath>

#include "convert.hpp"

namespace rover::vehicle {
namespace {

// The IDL's per-pod order [front, central, rear] from the model's pod index.
constexpr std::size_t kIdlOfPod[3] = {1, 0, 2};

double Seconds(double t_s) { return std::isfinite(t_s) ? t_s : -1.0; }

void ToIdl(const model::EndPodAngles& a, msg::EndPodTruth* out) {
  out->alpha_rad(a.alpha_rad);
  out->beta_rad(a.beta_rad);
  out->gamma_rad(a.gamma_rad);
}

void ToIdl(const assist::PredictedSample& s, const PredictionExtras& e, msg::PredictedConfiguration* out) {
  out->distance_m(s.distance_m);
  out->time_s(Seconds(s.time_s));
  out->placed(s.placed);
  ToIdl(s.config.front, &out->front());
  ToIdl(s.config.rear, &out->rear());
  out->gamma0_rad(s.config.gamma0_rad);
  out->body_pitch_rad(s.body_pitch_rad);
  out->body_roll_rad(s.body_roll_rad);
  const Eigen::Vector2d& origin = e.memory->origin_m();
  const Eigen::Vector3d along(std::cos(e.yaw_rad), std::sin(e.yaw_rad), 0.0);
  for (std::size_t j = 0; j < 3; ++j) {
    const std::size_t k = kIdlOfPod[j];
    out->known()[k] = s.known[j];
    const Eigen::Vector3d p = e.p_odom_m + (s.axle_m[j].x() - origin.x()) * along +
                              Eigen::Vector3d(0.0, 0.0, s.axle_m[j].y() - origin.y());
    out->axle_odom_m()[k].x(p.x());
    out->axle_odom_m()[k].y(p.y());
    out->axle_odom_m()[k].z(p.z());
  }
  out->sigma(s.sigma);
  out->sigma_c(s.sigma_c);
  out->stability(s.stability);
  out->tip_angle_rad(s.tip_angle_rad);
  out->wheel_demand_radps(s.wheel_demand_radps);
  out->saturates(s.saturates);
}

}  // namespace

void ToIdl(const VehicleConfig& config, const assist::Prediction& p, const PredictionExtras& e,
           msg::Prediction* out) {
  out->vehicle_id(config.vehicle_id);
  out->stamp_ns(e.stamp_ns);
  out->seq(e.seq);
  out->state_seq(e.state_seq);
  out->valid(p.valid);
  out->reason(p.valid ? "" : p.reason);
  out->command().angular_radps().z(e.command[model::kWz]);
  out->command().linear_mps().x(e.command[model::kVx]);
  out->known_ahead_m(p.known_ahead_m);
  out->min_stability(p.min_stability);
  out->min_stability_distance_m(p.min_stability_distance_m);
  out->stability_warn(config.assist.stability_warn);
  out->stability_critical(config.assist.stability_critical);
  out->samples().resize(p.valid ? p.n_samples : 0);
  for (std::size_t k = 0; k < out->samples().size(); ++k) ToIdl(p.samples[k], e, &out->samples()[k]);
  out->risers().resize(p.valid ? p.n_risers : 0);
  for (std::size_t i = 0; i < out->risers().size(); ++i) {
    const assist::RiserAhead& r = p.risers[i];
    msg::RiserAhead& m = out->risers()[i];
    m.pod(static_cast<uint8_t>(r.pod));
    m.height_m(r.height_m);
    m.complete(r.complete);
    m.distance_m(r.distance_m);
    m.time_s(Seconds(r.time_s));
    m.climb_margin(r.climb.margin);
    m.climbable(r.climb.climbable);
  }
  out->path().resize(assist::kPathPoses);
  for (std::size_t i = 0; i < assist::kPathPoses; ++i) {
    out->path()[i].x_m(p.path[i].x_m);
    out->path()[i].y_m(p.path[i].y_m);
    out->path()[i].yaw_rad(p.path[i].yaw_rad);
  }
  out->warning(e.warning != nullptr ? e.warning->text.data() : "");
  out->warning_level(static_cast<uint8_t>(e.warning != nullptr ? static_cast<int>(e.warning->level) : 0));
}

}  // namespace rover::vehicle
