#include "rover/operator/convert.hpp"

#include <algorithm>
#include <cmath>

#include "rover/common/format.hpp"

namespace rover::op {
namespace {
namespace db = rover::dashboard;

double SqrtVariance(double variance) {
  return std::isfinite(variance) && variance >= 0.0 ? std::sqrt(variance) : db::kNoData;
}

model::Twist FromIdl(const msg::BodyTwist& t) {
  const msg::Vector3& w = t.angular_radps();
  const msg::Vector3& v = t.linear_mps();
  return model::Twist(Eigen::Vector3d(w.x(), w.y(), w.z()), Eigen::Vector3d(v.x(), v.y(), v.z()));
}

db::EndPodView FromIdl(const msg::EndPodEstimate& p) {
  db::EndPodView v;
  v.alpha_rad = p.alpha_rad();
  v.beta_rad = p.beta_rad();
  v.gamma_rad = p.gamma_rad();
  // covariance: row-major 4x4 of (alpha, beta, alpha_rate, beta_rate).
  v.alpha_sigma_rad = SqrtVariance(p.covariance()[0]);
  v.beta_sigma_rad = SqrtVariance(p.covariance()[5]);
  v.gamma_sigma_rad = SqrtVariance(p.gamma_variance_rad2());
  v.has_contact = true;
  v.in_contact = p.in_contact();
  return v;
}

db::Vec3 FromIdl(const msg::Vector3& p) { return db::Vec3{p.x(), p.y(), p.z()}; }

template <std::size_t N>
std::array<double, N> Copy(const std::array<double, N>& a) {
  return a;
}
}  // namespace

db::Mode FromIdl(msg::VehicleMode mode) {
  switch (mode) {
    case msg::MODE_STARTING: return db::Mode::kStarting;
    case msg::MODE_DRIVING: return db::Mode::kDriving;
    case msg::MODE_STOPPED: return db::Mode::kStopped;
    case msg::MODE_STOPPED_NO_COMMAND: return db::Mode::kStoppedNoCommand;
    case msg::MODE_ESTOP: return db::Mode::kEstop;
    case msg::MODE_DEGRADED: return db::Mode::kDegraded;
  }
  return db::Mode::kNoState;
}

std::string ModeText(msg::VehicleMode mode) {
  switch (mode) {
    case msg::MODE_STARTING: return "STARTING";
    case msg::MODE_DRIVING: return "DRIVING";
    case msg::MODE_STOPPED: return "STOPPED";
    case msg::MODE_STOPPED_NO_COMMAND: return "STOPPED_NO_COMMAND";
    case msg::MODE_ESTOP: return "ESTOP";
    case msg::MODE_DEGRADED: return "DEGRADED";
  }
  return fmt::format("UNKNOWN({})", static_cast<int>(mode));
}

db::VehicleView FromIdl(const msg::VehicleState& s) {
  db::VehicleView v;
  v.has_state = true;
  v.vehicle_id = s.vehicle_id();
  v.stamp_ns = s.stamp_ns();
  v.seq = s.seq();
  v.mode = FromIdl(s.mode());
  v.mode_detail = s.mode_detail();
  v.singular = s.singular();
  v.b_min_abs = s.b_min_abs();
  v.d_condition = s.d_condition();
  v.commanded = FromIdl(s.commanded_twist());
  v.limited = FromIdl(s.limited_twist());
  v.measured = FromIdl(s.measured_twist());
  v.slip_residual_mps = s.slip_residual();
  v.saturation_scale = s.saturation_scale();
  v.wheel_rate_command_radps = Copy(s.wheel_rate_command_radps());
  v.wheel_rate_measured_radps = Copy(s.wheel_rate_measured_radps());
  v.front = FromIdl(s.front());
  v.rear = FromIdl(s.rear());
  v.gamma0_rad = s.gamma0_rad();
  v.sigma = s.sigma();
  v.sigma_c = s.sigma_c();
  const auto& t = s.traction();
  v.traction.wheel_torque_limit_nm = t.wheel_torque_limit_nm();
  v.traction.force_semi_axes_n = Copy(t.force_semi_axes_n());
  v.traction.moment_semi_axes_nm = Copy(t.moment_semi_axes_nm());
  v.traction.moment_axes_b = Copy(t.moment_axes_b());
  v.traction.sagittal_semi_axes_n = Copy(t.sagittal_semi_axes_n());
  v.traction.sagittal_major_angle_rad = t.sagittal_major_angle_rad();
  v.climb_step_height_m = s.climb_step_height_m();
  v.climb_margin = s.climb_margin();
  v.position_w_m = FromIdl(s.position_w_m());
  const auto& q = s.orientation_wb();
  v.orientation_wb = db::Quat{q.w(), q.x(), q.y(), q.z()};
  v.command_age_s = s.command_age_s();
  v.command_source = s.command_source();
  v.last_command_seq = s.last_command_seq();
  v.estop_latched = s.estop_latched();
  for (std::size_t k = 0; k < 3; ++k) {
    v.confidence.pod_slip_mps[k] = s.pod_slip_mps()[k];
    v.confidence.pod_slipping[k] = s.pod_slipping()[k];
    v.confidence.gamma_sigma_rad[k] = s.gamma_sigma_rad()[k];
  }
  v.confidence.estimate_uncertain = s.estimate_uncertain();
  return v;
}

db::DescriptionView FromIdl(const msg::VehicleDescription& d) {
  db::DescriptionView v;
  v.has_description = true;
  v.model_name = d.model_name();
  v.wheel_radius_m = d.wheel_radius_m();
  v.half_track_m = d.half_track_m();
  v.central_axle_b_m = FromIdl(d.central_axle_b_m());
  v.front.pivot_b_m = FromIdl(d.front().pivot_b_m());
  v.front.axle_pod_m = FromIdl(d.front().axle_pod_m());
  v.rear.pivot_b_m = FromIdl(d.rear().pivot_b_m());
  v.rear.axle_pod_m = FromIdl(d.rear().axle_pod_m());
  v.wheel_rate_limit_radps = d.wheel_rate_limit_radps();
  v.wheel_torque_limit_nm = d.wheel_torque_limit_nm();
  v.max_linear_mps = Copy(d.max_linear_mps());
  v.max_angular_radps = Copy(d.max_angular_radps());
  v.state_rate_hz = d.state_rate_hz();
  v.cmd_timeout_s = d.cmd_timeout_s();
  v.terrain_name = d.terrain_name();
  const std::size_t n = std::min(d.terrain_x_m().size(), d.terrain_z_m().size());
  v.terrain_x_m.assign(d.terrain_x_m().begin(), d.terrain_x_m().begin() + static_cast<long>(n));
  v.terrain_z_m.assign(d.terrain_z_m().begin(), d.terrain_z_m().begin() + static_cast<long>(n));
  return v;
}

db::DiagnosticsView FromIdl(const msg::Diagnostics& d) {
  db::DiagnosticsView v;
  v.has_diagnostics = true;
  v.loop_rate_hz = d.loop_rate_hz();
  v.period_p99_s = d.period_p99_s();
  v.compute_p99_s = d.compute_p99_s();
  v.missed_deadlines = d.missed_deadlines();
  v.watchdog_trips = d.watchdog_trips();
  v.rejected_total = d.rejected_nonfinite() + d.rejected_stale() + d.rejected_old_seq();
  return v;
}

db::PredictionView FromIdl(const msg::Prediction& p) {
  db::PredictionView v;
  v.has_prediction = true;
  v.valid = p.valid();
  v.reason = p.reason();
  v.seq = p.seq();
  v.known_ahead_m = p.known_ahead_m();
  v.min_stability = p.min_stability();
  v.min_stability_distance_m = p.min_stability_distance_m();
  v.stability_warn = p.stability_warn();
  v.stability_critical = p.stability_critical();
  v.warning = p.warning();
  v.warning_level = std::min<int>(p.warning_level(), 2);
  if (!v.valid) return v;  // an invalid prediction's numbers mean nothing
  v.n_samples = std::min(p.samples().size(), db::kMaxPredictedSamples);
  for (std::size_t k = 0; k < v.n_samples; ++k) {
    const msg::PredictedConfiguration& s = p.samples()[k];
    db::PredictedSampleView& out = v.samples[k];
    out.distance_m = s.distance_m();
    out.placed = s.placed();
    out.known = {s.known()[0], s.known()[1], s.known()[2]};
    out.stability = s.stability();
    out.sigma_c = s.sigma_c();
    out.saturates = s.saturates();
  }
  v.n_risers = std::min(p.risers().size(), db::kMaxRisersAhead);
  for (std::size_t i = 0; i < v.n_risers; ++i) {
    const msg::RiserAhead& r = p.risers()[i];
    v.risers[i] = db::RiserView{r.pod(),    r.height_m(),     r.complete(), r.distance_m(),
                                r.time_s(), r.climb_margin(), r.climbable()};
  }
  return v;
}

db::LinkHealth ToLinkHealth(const LinkSnapshot& link, double command_rate_hz, uint64_t commands_sent,
                            std::string input_source, std::string input_detail) {
  db::LinkHealth h;
  if (link.ever_received) {
    h.state_rate_hz = link.state_rate_hz;
    h.state_latency_s = link.latency_s;
    h.state_age_s = link.state_age_s;
    h.clock_synced = link.clock_synced;
    if (link.clock_synced) {
      h.clock_offset_s = link.clock_offset_s;
      h.rtt_s = link.rtt_s;
      if (link.newest_state_age_s >= 0.0) h.newest_state_age_s = link.newest_state_age_s;
    }
    h.state_loss = link.state_loss;
    h.state_stride = std::max<int>(1, static_cast<int>(link.state_stride));
  }
  h.command_rate_hz = command_rate_hz;
  h.commands_sent = commands_sent;
  h.input_source = std::move(input_source);
  h.input_detail = std::move(input_detail);
  if (link.lost) {
    h.input_detail = h.input_detail.empty() ? "LINK LOST" : "LINK LOST  " + h.input_detail;
  }
  return h;
}

void ToIdl(const OutgoingCommand& c, const std::string& vehicle_id, const std::string& operator_id,
           msg::BodyTwistCommand* out) {
  out->vehicle_id(vehicle_id);
  out->operator_id(operator_id);
  out->stamp_ns(c.stamp_ns);
  out->seq(c.seq);
  out->enable(c.enable);
  out->assist_override(c.assist_override);
  auto& a = out->twist().angular_radps();
  a.x(c.twist[model::kWx]);
  a.y(c.twist[model::kWy]);
  a.z(c.twist[model::kWz]);
  auto& l = out->twist().linear_mps();
  l.x(c.twist[model::kVx]);
  l.y(c.twist[model::kVy]);
  l.z(c.twist[model::kVz]);
}

void ToIdl(const OutgoingEstop& e, const std::string& vehicle_id, const std::string& operator_id,
           msg::EmergencyStop* out) {
  out->vehicle_id(vehicle_id);
  out->operator_id(operator_id);
  out->stamp_ns(e.stamp_ns);
  out->seq(e.seq);
  out->engaged(e.engaged);
  out->reason(e.reason);
}

void ToIdl(const std::vector<uint8_t>& bytes, const std::string& format, int64_t wall_ns,
           const std::string& frame_id, foxglove::CompressedImage* out) {
  const int64_t sec = wall_ns / 1'000'000'000;
  out->timestamp().sec(static_cast<uint32_t>(sec));
  out->timestamp().nsec(static_cast<uint32_t>(wall_ns - sec * 1'000'000'000));
  out->frame_id(frame_id);
  out->data(bytes);
  out->format(format);
}

}  // namespace rover::op
