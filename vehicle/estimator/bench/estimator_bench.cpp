#include <benchmark/benchmark.h>

#include <vector>

#include "rover/estimator/estimator.hpp"
#include "rover/estimator/vibration_canceller.hpp"
#include "rover/sim/simulator.hpp"

namespace {
// One Update() on recorded stair-climbing frames (recorded first, so only the
// estimator is timed), with the given options.
void RunUpdates(benchmark::State& state, const rover::estimator::EstimatorOptions& options) {
  rover::sim::SimOptions o;
  rover::sim::UseCalibratedSensors(&o);
  o.course = rover::sim::BuiltinCourse("stairs").value();
  o.joint_encoders_enabled = false;
  rover::sim::Simulator sim(o);
  std::vector<rover::hw::SensorFrame> frames;
  for (int k = 0; k < 3000; ++k) {
    sim.Step(sim.NoSlipWheelRates(0.3), 0.005);
    frames.push_back(sim.LatestSensors());
  }
  rover::estimator::Estimator est(options);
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
void BM_EstimatorUpdate(benchmark::State& state) { RunUpdates(state, {}); }
// The reference in the same run: the defaults without the terrain-trace anchor.
void BM_EstimatorUpdateWithoutTrace(benchmark::State& state) {
  rover::estimator::EstimatorOptions o;
  o.terrain_trace = false;
  RunUpdates(state, o);
}
// The vibration canceller on one frame of out-of-the-box IMUs rolling at 0.3 m/s (it runs
// before Update, beside it in the vehicle's cycle).
void BM_VibrationCancel(benchmark::State& state) {
  rover::sim::SimOptions o;
  o.course = rover::sim::BuiltinCourse("flat").value();
  rover::sim::Simulator sim(o);
  std::vector<rover::hw::SensorFrame> frames;
  for (int k = 0; k < 3000; ++k) {
    sim.Step(sim.NoSlipWheelRates(0.3), 0.005);
    frames.push_back(sim.LatestSensors());
  }
  rover::estimator::VibrationCanceller canceller;
  std::size_t i = 0;
  for (auto _ : state) {
    rover::hw::SensorFrame f = frames[i];
    canceller.Cancel(&f);
    benchmark::DoNotOptimize(f);
    if (++i == frames.size()) i = 0;
  }
}

BENCHMARK(BM_EstimatorUpdate);
BENCHMARK(BM_EstimatorUpdateWithoutTrace);
BENCHMARK(BM_VibrationCancel);
}  // namespace

BENCHMARK_MAIN();
