// Per-cycle costs of the kineto-static model (targets on the 2-core CI
// machine): full inverse path <= 2 us, planar closed form <= 0.2 us, ellipsoid
// (traction) <= 10 us; plus the forward model and the numeric null-space B, D.
#include <benchmark/benchmark.h>

#include "rover/model/model.hpp"

namespace {

using rover::model::Configuration;
using rover::model::Geometry;
using rover::model::Twist;

Configuration ClimbingConfiguration() {
  Configuration c;
  c.front = {0.2, 0.05, -0.6};
  c.rear = {-0.1, -0.03, 0.15};
  c.gamma0_rad = 0.05;
  return c;
}

// Configuration -> B, D (geometric) -> q_a -> wheel rates, saturation, conditioning.
void BM_InverseVelocityFullPath(benchmark::State& state) {
  const Geometry g;
  Configuration c = ClimbingConfiguration();
  const Twist V(Eigen::Vector3d(0.0, 0.05, 0.3), Eigen::Vector3d(0.8, 0.0, 0.02));
  for (auto _ : state) {
    benchmark::DoNotOptimize(c);
    auto r = rover::model::InverseVelocity(g, c, V, 8.0);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_InverseVelocityFullPath);

void BM_ReciprocalSystemGeometric(benchmark::State& state) {
  const Geometry g;
  Configuration c = ClimbingConfiguration();
  for (auto _ : state) {
    benchmark::DoNotOptimize(c);
    auto rs = rover::model::ComputeReciprocalSystem(g, c);
    benchmark::DoNotOptimize(rs);
  }
}
BENCHMARK(BM_ReciprocalSystemGeometric);

void BM_ReciprocalSystemNumeric(benchmark::State& state) {
  const Geometry g;
  Configuration c = ClimbingConfiguration();
  for (auto _ : state) {
    benchmark::DoNotOptimize(c);
    auto rs = rover::model::ComputeReciprocalSystemNumeric(g, c);
    benchmark::DoNotOptimize(rs);
  }
}
BENCHMARK(BM_ReciprocalSystemNumeric);

void BM_PlanarClosedForm(benchmark::State& state) {
  const Geometry g;
  double vx = 0.8;
  double vz = 0.02;
  double wy = 0.05;
  double wz = 0.3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(vx);
    benchmark::DoNotOptimize(vz);
    benchmark::DoNotOptimize(wy);
    benchmark::DoNotOptimize(wz);
    auto w = rover::model::PlanarFlatWheelRates(g, vx, vz, wy, wz);
    benchmark::DoNotOptimize(w);
  }
}
BENCHMARK(BM_PlanarClosedForm);

// Configuration -> B, D -> G -> force/moment ellipsoids, sagittal ellipse, sigma, sigma_c.
void BM_TractionEllipsoid(benchmark::State& state) {
  const Geometry g;
  Configuration c = ClimbingConfiguration();
  for (auto _ : state) {
    benchmark::DoNotOptimize(c);
    auto t = rover::model::Traction(g, c, 40.0);
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(BM_TractionEllipsoid);

void BM_ForwardVelocity(benchmark::State& state) {
  const Geometry g;
  Configuration c = ClimbingConfiguration();
  const Twist V(Eigen::Vector3d(0.0, 0.05, 0.3), Eigen::Vector3d(0.8, 0.0, 0.02));
  const rover::model::WheelRates w = rover::model::InverseVelocity(g, c, V, 8.0).wheel_rates_radps;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c);
    auto f = rover::model::ForwardVelocity(g, c, w);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_ForwardVelocity);

}  // namespace

BENCHMARK_MAIN();
