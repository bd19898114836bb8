// The predictor's update: 1.5 m at 5 cm (31 configurations, each with its reciprocal
// system, traction, inverse model and tip-over measure) on a memory traced over step40.
#include <benchmark/benchmark.h>

#include "rover/assist/predictor.hpp"
#include "rover/sim/simulator.hpp"
#include "rover/sim/terrain.hpp"

namespace {

using rover::assist::EstimateSample;

void BM_PredictOnStep40(benchmark::State& state) {
  rover::sim::SimOptions o;
  o.course = rover::sim::BuiltinCourse("step40").value();
  o.sensor_noise = false;
  rover::sim::Simulator sim(o);
  rover::assist::TerrainMemory memory(o.geometry);
  const auto sample = [&](double dt) {
    const rover::sim::GroundTruth& t = sim.Truth();
    EstimateSample s;
    s.valid = true;
    s.dt_s = dt;
    const Eigen::Vector3d v_H = rover::sim::VelocityOfOInLevelHeading(t);
    s.v_forward_mps = v_H.x();
    s.v_up_mps = v_H.z();
    s.body_pitch_rad = t.pitch_rad;
    s.config = t.config;
    return s;
  };
  memory.Update(sample(0.0));
  // 6 s at 0.3 m/s: the front pod up the step, the central pod before it.
  for (int k = 0; k < 1200; ++k) {
    (void)sim.Step(sim.NoSlipWheelRates(0.3, 0.0, 0.005), 0.005);
    memory.Update(sample(0.005));
  }
  rover::assist::Predictor predictor(o.geometry);
  for (auto _ : state) {
    const auto& p = predictor.Predict(memory, 0.3, 0.0, rover::assist::Pose2{}, 0.3);
    benchmark::DoNotOptimize(p.min_stability);
  }
}
BENCHMARK(BM_PredictOnStep40)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
