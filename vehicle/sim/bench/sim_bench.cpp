#include <benchmark/benchmark.h>

#include "rover/sim/simulator.hpp"

namespace {
void BM_SimStep(benchmark::State& state) {
  rover::sim::SimOptions o;
  rover::sim::UseCalibratedSensors(&o);
  o.course = rover::sim::BuiltinCourse("stairs").value();
  rover::sim::Simulator sim(o);
  const rover::sim::WheelRates cmd = rover::sim::WheelRates::Constant(1.25);
  int k = 0;
  for (auto _ : state) {
    if (++k == 2000) {  // start over before the course ends
      state.PauseTiming();
      sim = rover::sim::Simulator(o);
      k = 0;
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(sim.Step(cmd, 0.005));
  }
}
BENCHMARK(BM_SimStep);
}  // namespace

BENCHMARK_MAIN();
