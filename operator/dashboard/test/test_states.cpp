#include "test_states.hpp"

#include <cmath>
#include <algorithm>
#include <random>

namespace rover::dashboard::testing {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Quat PitchQuat(double pitch_rad) { return {std::cos(0.5 * pitch_rad), 0.0, std::sin(0.5 * pitch_rad), 0.0}; }

DescriptionView DefaultDescription() {
  DescriptionView d;
  d.has_description = true;
  d.model_name = "roburoc6-default";
  d.wheel_radius_m = 0.24;
  d.half_track_m = 0.30;
  d.central_axle_b_m = {0.0, 0.0, 0.12};
  d.front.pivot_b_m = {0.0, 0.0, 0.0};
  d.front.axle_pod_m = {0.55, 0.0, 0.12};
  d.rear.pivot_b_m = {0.0, 0.0, 0.0};
  d.rear.axle_pod_m = {-0.55, 0.0, 0.12};
  d.wheel_rate_limit_radps = 8.0;
  d.wheel_torque_limit_nm = 40.0;
  d.max_linear_mps = {1.0, 0.0, 0.2};
  d.max_angular_radps = {0.0, 0.5, 1.0};
  d.state_rate_hz = 50.0;
  d.cmd_timeout_s = 0.5;
  d.terrain_name = "step_0.30m";
  // Flat to x = 1.084 m, a vertical face, then a 0.30 m plateau.
  d.terrain_x_m = {-5.0, 1.084, 1.084, 6.0};
  d.terrain_z_m = {0.0, 0.0, 0.30, 0.30};
  return d;
}

PredictionView StepPrediction(bool critical) {
  PredictionView p;
  p.has_prediction = true;
  p.valid = true;
  p.seq = 812;
  p.age_s = 0.12;
  p.known_ahead_m = 0.60;
  p.stability_warn = 0.5;
  p.stability_critical = 0.25;
  constexpr double kSpeedMps = 0.25;
  p.n_samples = kMaxPredictedSamples;
  double min_stability = 2.0;
  for (std::size_t k = 0; k < p.n_samples; ++k) {
    PredictedSampleView& s = p.samples[k];
    s.distance_m = 0.05 * static_cast<double>(k);
    s.placed = true;
    s.known = {k == 0, s.distance_m <= 0.60 + 1e-9, s.distance_m <= 1.15 + 1e-9};
    // Dips where the central (0.45 m) and the rear (1.00 m) pod climb the step.
    const double central = std::exp(-std::pow((s.distance_m - 0.45) / 0.10, 2));
    const double rear = std::exp(-std::pow((s.distance_m - 1.00) / 0.12, 2));
    s.stability = 1.0 - 0.38 * central - (critical ? 0.82 : 0.30) * rear;
    s.sigma_c = 1.2 - 0.6 * central - 0.5 * rear;
    s.saturates = critical && std::abs(s.distance_m - 1.00) < 0.06;
    if (s.stability < min_stability) {
      min_stability = s.stability;
      p.min_stability_distance_m = s.distance_m;
    }
  }
  p.min_stability = min_stability;
  p.n_risers = 2;
  p.risers[0] = {0, 0.30, true, 0.45, 0.45 / kSpeedMps, 1.60, true};
  p.risers[1] = {2, 0.30, true, 1.00, 1.00 / kSpeedMps, critical ? 0.80 : 1.30, !critical};
  if (critical) {
    p.warning = "rear pod meets a 0.30 m riser in 4.0 s: climb margin 0.80";
    p.warning_level = 2;
  } else {
    p.warning = "central pod meets a 0.30 m riser in 1.8 s: climb margin 1.60";
    p.warning_level = 1;
  }
  return p;
}

DashboardInput StepClimbInput(History& history) {
  DashboardInput in;
  in.description = DefaultDescription();
  VehicleView& s = in.state;
  s.has_state = true;
  s.vehicle_id = "rover1";
  s.stamp_ns = 1'797'178'500'123'000'000;
  s.seq = 4711;
  s.mode = Mode::kDriving;
  s.mode_detail = "following rover/cmd";
  s.b_min_abs = 0.41;
  s.d_condition = 4.2;
  s.commanded = model::Twist({0.0, 0.0, 0.05}, {0.30, 0.0, 0.0});
  s.limited = model::Twist({0.0, 0.0, 0.05}, {0.25, 0.0, 0.0});
  s.measured = model::Twist({0.0, 0.01, 0.04}, {0.22, 0.0, 0.01});
  s.slip_residual_mps = 0.012;
  s.saturation_scale = 0.83;
  s.wheel_rate_command_radps = {1.6, 0.9, 1.2, 0.8, 1.1, 0.9};
  s.wheel_rate_measured_radps = {1.5, 1.0, 1.1, 0.8, 1.0, 1.0};
  // Front pod pitched nose-up 20 deg onto the step edge (contact 60 deg up).
  s.front = {-20.0 * kDeg, 1.0 * kDeg, -40.0 * kDeg, 0.6 * kDeg, 1.1 * kDeg, 2.0 * kDeg, true, true};
  s.rear = {0.5 * kDeg, -0.5 * kDeg, 0.0, 0.3 * kDeg, 0.7 * kDeg, 1.0 * kDeg, true, true};
  s.gamma0_rad = 0.0;
  s.sigma = 0.73;
  s.sigma_c = 0.91;
  s.traction.wheel_torque_limit_nm = 40.0;
  s.traction.force_semi_axes_n = {380.0, 150.0, 90.0};
  s.traction.sagittal_semi_axes_n = {380.0, 150.0};
  s.traction.sagittal_major_angle_rad = 25.0 * kDeg;
  s.traction.moment_semi_axes_nm = {120.0, 70.0, 30.0};
  // Axes: rotated about y by 20 deg (columns x', y, z').
  const double c = std::cos(20.0 * kDeg);
  const double sn = std::sin(20.0 * kDeg);
  s.traction.moment_axes_b = {c, 0.0, -sn, 0.0, 1.0, 0.0, sn, 0.0, c};
  s.climb_step_height_m = 0.30;
  s.climb_margin = 1.30;
  s.position_w_m = {0.40, 0.0, 0.12};
  s.orientation_wb = PitchQuat(-2.0 * kDeg);
  s.command_age_s = 0.012;
  s.command_source = "rover/cmd";
  s.last_command_seq = 1203;
  s.confidence.pod_slip_mps = {0.04, 0.01, -0.02};
  s.confidence.pod_slipping = {false, false, false};
  s.confidence.gamma_sigma_rad = {2.0 * kDeg, 1.5 * kDeg, 1.0 * kDeg};
  s.confidence.estimate_uncertain = false;
  in.diagnostics = {true, 100.0, 0.0102, 0.00031, 0, 0, 2};
  in.link.state_rate_hz = 49.8;
  in.link.state_latency_s = 0.0021;
  in.link.clock_synced = true;
  in.link.clock_offset_s = 0.0004;
  in.link.rtt_s = 0.0049;
  in.link.state_loss = 0.004;
  in.link.state_age_s = 0.008;
  in.link.newest_state_age_s = 0.0101;
  in.link.command_rate_hz = 50.0;
  in.link.commands_sent = 1203;
  in.link.input_source = "mission";
  in.link.input_detail = "segment 3/7 (vx=0.3)";
  in.wall_ns = s.stamp_ns;
  in.prediction = StepPrediction(false);

  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.01);
  history.Clear();
  for (int i = 0; i < 1000; ++i) {
    const double t = 100.0 + i * 0.02;
    const double ramp = std::clamp((i - 600) / 300.0, 0.0, 1.0);  // climbing starts at -8 s
    history.Push({t, 0.2 + 0.53 * ramp + noise(rng), 0.05 + 0.86 * ramp + noise(rng)});
  }
  in.history = &history;
  return in;
}

namespace {

// The prediction strip's own cases: critical, not valid, stale.
void AppendPredictionConfigurations(const DashboardInput& base, std::vector<NamedInput>* out) {
  {
    DashboardInput in = base;
    in.prediction = StepPrediction(true);
    out->push_back({"prediction_critical", in});
  }
  {
    DashboardInput in = base;
    in.prediction = PredictionView{};
    in.prediction.has_prediction = true;
    in.prediction.valid = false;
    in.prediction.reason = "no terrain memory yet";
    in.prediction.age_s = 0.05;
    out->push_back({"prediction_invalid", in});
  }
  {
    DashboardInput in = base;
    in.prediction.age_s = 3.4;
    out->push_back({"prediction_stale", in});
  }
}

}  // namespace

std::vector<NamedInput> AllConfigurations(History& history) {
  const DashboardInput base = StepClimbInput(history);
  std::vector<NamedInput> out;
  out.push_back({"sample", base});
  out.push_back({"nodata", DashboardInput{}});
  {
    DashboardInput in = base;
    in.state.mode = Mode::kDegraded;
    in.state.mode_detail = "speed limited: uncertain estimate";
    in.state.confidence.estimate_uncertain = true;
    in.state.confidence.pod_slipping = {true, false, false};
    in.state.confidence.pod_slip_mps = {0.21, 0.01, -0.02};
    in.state.confidence.gamma_sigma_rad = {0.25, 0.05, 0.02};
    out.push_back({"uncertain", in});
  }
  {
    DashboardInput in = base;
    in.state.mode = Mode::kDegraded;
    in.state.mode_detail = "all pods slipping";
    in.state.confidence.estimate_uncertain = true;
    in.state.confidence.pod_slipping = {true, true, true};
    in.state.confidence.pod_slip_mps = {0.21, -0.15, 0.3};
    in.state.confidence.gamma_sigma_rad = {1.4, 0.3, 0.1};
    out.push_back({"slipping", in});
  }
  {
    DashboardInput in = base;
    in.state.mode = Mode::kEstop;
    in.state.mode_detail = "e-stop pressed";
    in.state.estop_latched = true;
    in.state.singular = true;
    in.state.b_min_abs = 0.0004;
    in.state.d_condition = 1.2e6;
    in.state.saturation_scale = 0.2;
    in.state.wheel_rate_measured_radps = {9.0, -9.5, 0.0, 0.0, 8.5, -0.2};
    out.push_back({"estop_singular", in});
  }
  {
    DashboardInput in = base;
    in.state.mode = Mode::kStoppedNoCommand;
    in.state.mode_detail = "command timeout";
    in.state.command_age_s = 0.9;
    in.link.state_age_s = 2.5;
    in.link.state_rate_hz = 12.0;
    in.diagnostics.missed_deadlines = 3;
    in.diagnostics.watchdog_trips = 1;
    out.push_back({"stale", in});
  }
  {
    DashboardInput in = base;
    in.description = DescriptionView{};
    out.push_back({"no_description", in});
  }
  {
    DashboardInput in = base;
    in.state.sigma = kNoData;
    in.state.climb_margin = kNoData;
    in.state.wheel_rate_measured_radps[2] = kNoData;
    in.state.front.alpha_rad = kNoData;
    in.state.rear.beta_sigma_rad = kNoData;
    in.state.gamma0_rad = kNoData;
    in.state.traction.sagittal_semi_axes_n[1] = kNoData;
    in.state.traction.moment_axes_b[4] = kNoData;
    in.state.orientation_wb = Quat{};
    in.state.confidence.pod_slip_mps = {kNoData, kNoData, kNoData};
    in.diagnostics.has_diagnostics = false;
    in.link.state_latency_s = kNoData;
    in.history = nullptr;
    out.push_back({"nan_fields", in});
  }
  {
    DashboardInput in = base;
    in.state.front.in_contact = false;
    in.state.rear.has_contact = false;
    in.state.climb_margin = 0.6;
    in.state.sigma_c = 0.15;
    out.push_back({"lost_contact", in});
  }
  {
    DashboardInput in = base;
    in.state.mode = Mode::kStopped;
    in.state.mode_detail = "waiting for a command";
    in.state.command_age_s = -1.0;
    in.state.command_source.clear();
    in.description.wheel_rate_limit_radps = kNoData;
    in.description.max_linear_mps = {kNoData, kNoData, kNoData};
    in.link.input_source.clear();
    in.link.input_detail.clear();
    out.push_back({"stopped", in});
  }
  AppendPredictionConfigurations(base, &out);
  return out;
}

}  // namespace rover::dashboard::testing
