#include "convert.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <string>

#include "rover/common/format.hpp"

namespace rover::vehicle {
namespace {
void Set(msg::Vector3& v, double x, double y, double z) {
  v.x(x);
  v.y(y);
  v.z(z);
}
void ToIdl(const model::Twist& t, msg::BodyTwist* out) {
  Set(out->angular_radps(), t[model::kWx], t[model::kWy], t[model::kWz]);
  Set(out->linear_mps(), t[model::kVx], t[model::kVy], t[model::kVz]);
}
Eigen::Vector3d FromIdl(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }
model::Twist FromIdl(const msg::BodyTwist& t) {
  return model::Twist(FromIdl(t.angular_radps()), FromIdl(t.linear_mps()));
}
void ToIdl(const PodEstimate& p, msg::EndPodEstimate* out) {
  out->alpha_rad(p.alpha_rad);
  out->beta_rad(p.beta_rad);
  out->gamma_rad(p.gamma_rad);
  out->alpha_rate_radps(p.alpha_rate_radps);
  out->beta_rate_radps(p.beta_rate_radps);
  out->covariance(p.covariance);
  out->gamma_variance_rad2(0.0);  // the gamma observer reports no variance
  out->in_contact(p.in_contact);
}
template <class Array>
void Copy3x3(const Eigen::Matrix3d& m, Array& out) {
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) out[static_cast<std::size_t>(3 * c + r)] = m(r, c);
  }
}
void ToIdl(const model::EndPodGeometry& g, msg::PodGeometry* out) {
  Set(out->pivot_b_m(), g.p_OJ_B.x(), g.p_OJ_B.y(), g.p_OJ_B.z());
  Set(out->axle_pod_m(), g.p_JC_P.x(), g.p_JC_P.y(), g.p_JC_P.z());
  out->mass_kg(g.mass_kg);
}
}  // namespace

void ToIdl(const VehicleConfig& config, const LoopDiagnostics& loop, const char* plant_kind, uint64_t seq,
           msg::Diagnostics* out) {
  out->vehicle_id(config.vehicle_id);
  out->stamp_ns(loop.stamp_ns);
  out->seq(seq);
  out->loop_rate_hz(config.loop_rate_hz);
  out->period_p50_s(loop.period_s.Percentile(50));
  out->period_p99_s(loop.period_s.Percentile(99));
  out->period_max_s(loop.period_s.Max());
  out->compute_p50_s(loop.compute_s.Percentile(50));
  out->compute_p99_s(loop.compute_s.Percentile(99));
  out->compute_max_s(loop.compute_s.Max());
  out->cycles(loop.cycles);
  out->missed_deadlines(loop.missed_deadlines);
  out->command_rate_hz(loop.command_rate_hz);
  const control::Counters& c = loop.counters;
  out->rejected_nonfinite(c.nonfinite);
  out->clamped_out_of_range(c.clamped);
  out->rejected_stale(c.stale);
  out->rejected_old_seq(c.old_seq);
  out->ignored_other_vehicle(c.other_vehicle);
  out->estop_events(c.estop_events);
  out->watchdog_trips(c.watchdog_trips);
  msg::DiagnosticValue plant_kv, plant_time_kv;
  plant_kv.key("plant");
  plant_kv.value(std::string(plant_kind) + (loop.plant.ok ? " ok" : std::string(" ") + loop.plant.reason));
  plant_time_kv.key("plant_step_p99_us");
  plant_time_kv.value(fmt::format("{:.1f}", loop.plant_s.Percentile(99) * 1e6));
  out->values({plant_kv, plant_time_kv});
}

msg::VehicleMode ToIdl(control::Mode mode) {
  switch (mode) {
    case control::Mode::kStarting: return msg::MODE_STARTING;
    case control::Mode::kDriving: return msg::MODE_DRIVING;
    case control::Mode::kStopped: return msg::MODE_STOPPED;
    case control::Mode::kStoppedNoCommand: return msg::MODE_STOPPED_NO_COMMAND;
    case control::Mode::kEstop: return msg::MODE_ESTOP;
    case control::Mode::kDegraded: return msg::MODE_DEGRADED;
  }
  return msg::MODE_STOPPED;
}

control::BodyTwistCommand FromIdl(const msg::BodyTwistCommand& in) {
  control::BodyTwistCommand out;
  out.vehicle_id = in.vehicle_id();
  out.stamp_ns = in.stamp_ns();
  out.seq = in.seq();
  out.operator_id = in.operator_id();
  out.twist = FromIdl(in.twist());
  out.enable = in.enable();
  out.assist_override = in.assist_override();
  return out;
}

control::CmdVel FromIdl(const geometry_msgs::msg::dds_::Twist_& in) {
  control::CmdVel out;
  out.twist = model::Twist(Eigen::Vector3d(in.angular().x(), in.angular().y(), in.angular().z()),
                           Eigen::Vector3d(in.linear().x(), in.linear().y(), in.linear().z()));
  return out;
}

control::EmergencyStop FromIdl(const msg::EmergencyStop& in) {
  control::EmergencyStop out;
  out.vehicle_id = in.vehicle_id();
  out.stamp_ns = in.stamp_ns();
  out.seq = in.seq();
  out.operator_id = in.operator_id();
  out.engaged = in.engaged();
  out.reason = in.reason();
  return out;
}

void ToIdl(const VehicleConfig& config, const CycleOutput& c, const StateExtras& extras,
           msg::VehicleState* out) {
  out->vehicle_id(config.vehicle_id);
  out->stamp_ns(extras.stamp_ns);
  out->seq(extras.seq);
  out->mode(ToIdl(c.control.mode));
  out->mode_detail(c.control.detail);
  out->singular(c.inverse.singular);
  out->b_min_abs(c.inverse.b_min_abs);
  out->d_condition(c.inverse.d_condition);
  ToIdl(c.control.commanded, &out->commanded_twist());
  ToIdl(c.control.limited, &out->limited_twist());
  ToIdl(c.forward.V_WB_B, &out->measured_twist());
  out->slip_residual(c.forward.residual_norm);
  out->saturation_scale(c.inverse.saturation_scale);
  for (std::size_t i = 0; i < 6; ++i) {
    out->wheel_rate_command_radps()[i] = c.wheel_command_radps[static_cast<Eigen::Index>(i)];
    out->wheel_rate_measured_radps()[i] = c.wheel_measured_radps[static_cast<Eigen::Index>(i)];
  }
  ToIdl(c.estimate.front, &out->front());
  ToIdl(c.estimate.rear, &out->rear());
  out->gamma0_rad(c.estimate.config.gamma0_rad);
  out->sigma(c.traction.sigma);
  out->sigma_c(c.traction.sigma_c);
  auto& t = out->traction();
  t.wheel_torque_limit_nm(config.geometry.wheel_torque_limit_nm);
  for (std::size_t k = 0; k < 3; ++k) {
    t.force_semi_axes_n()[k] = c.traction.force.semi_axes[static_cast<Eigen::Index>(k)];
    t.moment_semi_axes_nm()[k] = c.traction.moment.semi_axes[static_cast<Eigen::Index>(k)];
  }
  Copy3x3(c.traction.force.axes, t.force_axes_b());
  Copy3x3(c.traction.moment.axes, t.moment_axes_b());
  t.sagittal_semi_axes_n()[0] = c.traction.sagittal.semi_axes[0];
  t.sagittal_semi_axes_n()[1] = c.traction.sagittal.semi_axes[1];
  t.sagittal_major_angle_rad(c.traction.sagittal.major_axis_elevation_rad);
  out->climb_step_height_m(config.climb_step_height_m);
  out->climb_margin(c.climb.margin);
  if (extras.odometry != nullptr) {
    const Eigen::Vector3d& p = extras.odometry->position_m();
    Set(out->position_w_m(), p.x(), p.y(), p.z());
    const Eigen::Quaterniond& q = extras.odometry->orientation();
    out->orientation_wb().w(q.w());
    out->orientation_wb().x(q.x());
    out->orientation_wb().y(q.y());
    out->orientation_wb().z(q.z());
  } else {
    Set(out->position_w_m(), 0.0, 0.0, 0.0);
    out->orientation_wb().w(1.0);
    out->orientation_wb().x(0.0);
    out->orientation_wb().y(0.0);
    out->orientation_wb().z(0.0);
  }
  out->command_age_s(c.control.command_age_s);
  out->command_source(control::SourceName(c.control.source));
  out->last_command_seq(c.control.last_command_seq);
  out->estop_latched(c.control.estop_latched);
  // The estimator indexes pods [central, front, rear]; the wire uses the wheel order.
  constexpr std::array<std::size_t, 3> kWirePod{1, 0, 2};
  for (std::size_t k = 0; k < 3; ++k) {
    out->pod_slip_mps()[k] = c.estimate.slip_mps[kWirePod[k]];
    out->pod_slipping()[k] = c.estimate.slipping[kWirePod[k]];
    out->gamma_sigma_rad()[k] = c.estimate.gamma_sigma_rad[kWirePod[k]];
  }
  out->estimate_uncertain(c.estimate_uncertain);
  out->sensor_seq(c.sensor_seq);
  out->sensor_stamp_ns(static_cast<int64_t>(std::llround(c.sensor_stamp_s * 1e9)));
}

void ToIdl(const VehicleConfig& config, const std::vector<double>& terrain_x_m,
           const std::vector<double>& terrain_z_m, int64_t stamp_ns, msg::VehicleDescription* out) {
  const auto& g = config.geometry;
  out->vehicle_id(config.vehicle_id);
  out->stamp_ns(stamp_ns);
  out->model_name("roburoc-like six-wheel, three pods, passive pitch/roll joints");
  out->wheel_radius_m(g.wheel_radius_m);
  out->half_track_m(g.half_track_m);
  Set(out->central_axle_b_m(), g.p_OC0_B.x(), g.p_OC0_B.y(), g.p_OC0_B.z());
  out->central_mass_kg(g.central_mass_kg);
  ToIdl(g.front, &out->front());
  ToIdl(g.rear, &out->rear());
  out->friction_mu(g.friction_mu);
  out->wheel_rate_limit_radps(g.wheel_rate_limit_radps);
  out->wheel_torque_limit_nm(g.wheel_torque_limit_nm);
  const auto& axes = config.control.limits.axes;
  for (std::size_t i = 0; i < 3; ++i) {
    out->max_angular_radps()[i] = axes[i].max_abs;
    out->max_angular_accel_radps2()[i] = axes[i].max_accel;
    out->max_linear_mps()[i] = axes[i + 3].max_abs;
    out->max_linear_accel_mps2()[i] = axes[i + 3].max_accel;
    out->max_linear_decel_mps2()[i] = axes[i + 3].max_decel;
  }
  out->loop_rate_hz(config.loop_rate_hz);
  out->state_rate_hz(config.state_rate_hz);
  out->cmd_timeout_s(config.control.cmd_timeout_s);
  out->plant(config.plant);
  out->terrain_name(config.plant == "sim" ? config.sim.course : "");
  out->terrain_x_m(terrain_x_m);
  out->terrain_z_m(terrain_z_m);
}

}  // namespace rover::vehicle
