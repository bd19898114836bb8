// The operator app's per-frame path, from the wire types: VehicleState +
// VehicleDescription + Diagnostics -> FromIdl -> render -> PNG (snapshot) or
// JPEG -> CompressedImage (published frame). The renderer alone is measured in
// operator/dashboard/bench (docs/BENCHMARKS.md); this measures what the
// app adds and the whole path it runs on its render thread.
#include <benchmark/benchmark.h>

#include <cmath>

#include "rover/dashboard/renderer.hpp"
#include "rover/dashboard/snapshot.hpp"
#include "rover/operator/convert.hpp"

namespace {
using namespace rover;

// A state like the vehicle publishes mid-climb on step40 (front pod up the
// step, all fields finite, a full 30 s history).
struct Scene {
  msg::VehicleState state;
  msg::VehicleDescription description;
  msg::Diagnostics diagnostics;
  dashboard::History history{1500};

  Scene() {
    auto& s = state;
    s.vehicle_id("rover1");
    s.stamp_ns(1'765'000'000'000'000'000);
    s.seq(1234);
    s.mode(msg::MODE_DRIVING);
    s.mode_detail("rover/cmd from 'operator'");
    s.b_min_abs(0.31);
    s.d_condition(4.2);
    s.commanded_twist().linear_mps().x(0.3);
    s.limited_twist().linear_mps().x(0.3);
    s.measured_twist().linear_mps().x(0.28);
    s.measured_twist().angular_radps().y(-0.05);
    s.slip_residual(0.02);
    s.saturation_scale(1.0);
    s.wheel_rate_command_radps({1.6, 1.6, 1.2, 1.2, 1.1, 1.1});
    s.wheel_rate_measured_radps({1.55, 1.58, 1.21, 1.19, 1.1, 1.12});
    std::array<double, 16> cov{};
    cov[0] = 4e-4;
    cov[5] = 2.5e-4;
    s.front().alpha_rad(-0.45);
    s.front().gamma_rad(1.2);
    s.front().covariance(cov);
    s.front().gamma_variance_rad2(0.004);
    s.front().in_contact(true);
    s.rear().alpha_rad(0.08);
    s.rear().gamma_rad(0.0);
    s.rear().covariance(cov);
    s.rear().in_contact(true);
    s.gamma0_rad(0.0);
    s.sigma(285.0);
    s.sigma_c(0.92);
    auto& t = s.traction();
    t.wheel_torque_limit_nm(40.0);
    t.force_semi_axes_n({520.0, 310.0, 90.0});
    t.force_axes_b({1, 0, 0, 0, 0, 1, 0, 1, 0});
    t.moment_semi_axes_nm({180.0, 95.0, 40.0});
    t.moment_axes_b({0, 0, 1, 1, 0, 0, 0, 1, 0});
    t.sagittal_semi_axes_n({520.0, 310.0});
    t.sagittal_major_angle_rad(0.35);
    s.climb_step_height_m(0.40);
    s.climb_margin(1.3);
    s.position_w_m().x(3.1);
    s.position_w_m().z(0.36);
    const double pitch = -0.12;
    s.orientation_wb().w(std::cos(pitch / 2));
    s.orientation_wb().y(std::sin(pitch / 2));
    s.command_age_s(0.011);
    s.command_source("rover/cmd");
    s.last_command_seq(99);

    auto& d = description;
    d.vehicle_id("rover1");
    d.model_name("roburoc6");
    d.wheel_radius_m(0.24);
    d.half_track_m(0.30);
    d.central_axle_b_m().z(0.12);
    d.front().axle_pod_m().x(0.55);
    d.front().axle_pod_m().z(0.12);
    d.rear().axle_pod_m().x(-0.55);
    d.rear().axle_pod_m().z(0.12);
    d.wheel_rate_limit_radps(8.0);
    d.wheel_torque_limit_nm(40.0);
    d.max_linear_mps({1.0, 0.0, 0.1});
    d.max_angular_radps({0.0, 0.3, 1.0});
    d.state_rate_hz(50.0);
    d.cmd_timeout_s(0.25);
    d.terrain_name("step40");
    std::vector<double> x, z;
    for (int i = 0; i <= 140; ++i) {  // every 10 cm, the step at 3.5 m
      const double xi = 0.1 * i;
      x.push_back(xi);
      z.push_back(xi < 3.5 ? 0.0 : 0.40);
    }
    d.terrain_x_m(x);
    d.terrain_z_m(z);

    diagnostics.loop_rate_hz(100.0);
    diagnostics.period_p99_s(0.0104);
    diagnostics.compute_p99_s(0.0003);

    for (int i = 0; i < 1500; ++i) {
      history.Push({0.02 * i, 280.0 + 30.0 * std::sin(0.01 * i), 0.9 + 0.1 * std::cos(0.01 * i)});
    }
  }

  dashboard::DashboardInput Input() const {
    dashboard::DashboardInput in;
    in.state = op::FromIdl(state);
    in.description = op::FromIdl(description);
    in.diagnostics = op::FromIdl(diagnostics);
    op::LinkSnapshot link;
    link.ever_received = true;
    link.state_rate_hz = 50.0;
    link.latency_s = 0.0008;
    link.state_age_s = 0.01;
    in.link = op::ToLinkHealth(link, 50.0, 4000, "mission", "segment 2/3");
    in.history = &history;
    in.wall_ns = state.stamp_ns();
    return in;
  }
};

const Scene& TheScene() {
  static const Scene scene;
  return scene;
}

// FromIdl of state + description + diagnostics (the description's terrain copy included).
void BM_FromIdl(benchmark::State& st) {
  const auto& scene = TheScene();
  for (auto _ : st) {
    auto in = scene.Input();
    benchmark::DoNotOptimize(in);
  }
}
BENCHMARK(BM_FromIdl)->Unit(benchmark::kMicrosecond);

void BM_ConvertAndRender(benchmark::State& st) {
  const auto& scene = TheScene();
  dashboard::DashboardRenderer renderer;
  for (auto _ : st) {
    const auto in = scene.Input();
    benchmark::DoNotOptimize(renderer.Render(in).data);
  }
}
BENCHMARK(BM_ConvertAndRender)->Unit(benchmark::kMillisecond);

// The periodic snapshot: convert + render + PNG (compression from the config).
void BM_SnapshotPng(benchmark::State& st) {
  const auto& scene = TheScene();
  dashboard::DashboardRenderer renderer;
  const int compression = static_cast<int>(st.range(0));
  std::size_t bytes = 0;
  for (auto _ : st) {
    const auto png = dashboard::EncodePng(renderer.Render(scene.Input()), compression);
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  st.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_SnapshotPng)->Arg(1)->Arg(6)->Unit(benchmark::kMillisecond);

// A published frame: convert + render + JPEG + CompressedImage.
void BM_PublishedFrameJpeg(benchmark::State& st) {
  const auto& scene = TheScene();
  dashboard::DashboardRenderer renderer;
  foxglove::CompressedImage msg;
  const int quality = static_cast<int>(st.range(0));
  std::size_t bytes = 0;
  for (auto _ : st) {
    const auto jpeg = dashboard::EncodeJpeg(renderer.Render(scene.Input()), quality);
    op::ToIdl(jpeg, "jpeg", scene.state.stamp_ns(), "dashboard/rover1", &msg);
    bytes = jpeg.size();
    benchmark::DoNotOptimize(msg.data().data());
  }
  st.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_PublishedFrameJpeg)->Arg(80)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
