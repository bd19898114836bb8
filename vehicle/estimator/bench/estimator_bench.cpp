#include <benchmark/benchmark.h>

#include <vector>

#include "rover/estimator/estimator.hpp"
#include "rover/sim/simulator.hpp"

namespace {
// One Update() on recorded stair-climbing frames (recorded first, so only the
// estimator is timed).
void BM_EstimatorUpdate(benchmark::State& state) {
  rover::sim::SimOptions o;
  o.course = rover::sim::BuiltinCourse("stairs").value();
  o.joint_encoders_enabled = false;
  rover::sim::Simulator sim(o);
  std::vector<rover::hw::SensorFrame> frames;
  for (int k = 0; k < 3000; ++k) {
    sim.Step(sim.NoSlipWheelRates(0.3), 0.005);
    frames.push_back(sim.LatestSensors());
  }
  rover::estimator::Estimator est;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(est.Update(frames[i]));
    if (++i == frames.size()) {
      i = 0;
      state.PauseTiming();
      est.Reset();
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_EstimatorUpdate);
}  // namespace

BENCHMARK_MAIN();
