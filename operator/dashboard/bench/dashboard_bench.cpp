// One 1280x720 dashboard frame (target <= 5 ms median) and its PNG / JPEG encodes.
#include <benchmark/benchmark.h>

#include "../test/test_states.hpp"
#include "rover/dashboard/renderer.hpp"
#include "rover/dashboard/snapshot.hpp"

namespace rover::dashboard {
namespace {

void BM_RenderFrame(benchmark::State& state) {
  History history;
  const DashboardInput in = testing::StepClimbInput(history);
  DashboardRenderer renderer;
  for (auto _ : state) {
    const cv::Mat& frame = renderer.Render(in);
    benchmark::DoNotOptimize(frame.data);
  }
}
BENCHMARK(BM_RenderFrame)->Unit(benchmark::kMillisecond);

void BM_RenderNoData(benchmark::State& state) {
  const DashboardInput in;
  DashboardRenderer renderer;
  for (auto _ : state) benchmark::DoNotOptimize(renderer.Render(in).data);
}
BENCHMARK(BM_RenderNoData)->Unit(benchmark::kMillisecond);

void BM_EncodePng(benchmark::State& state) {
  History history;
  DashboardRenderer renderer;
  const cv::Mat frame = renderer.Render(testing::StepClimbInput(history)).clone();
  const int compression = static_cast<int>(state.range(0));
  std::size_t bytes = 0;
  for (auto _ : state) {
    const auto png = EncodePng(frame, compression);
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_EncodePng)->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond);

void BM_EncodeJpeg(benchmark::State& state) {
  History history;
  DashboardRenderer renderer;
  const cv::Mat frame = renderer.Render(testing::StepClimbInput(history)).clone();
  const int quality = static_cast<int>(state.range(0));
  std::size_t bytes = 0;
  for (auto _ : state) {
    const auto jpg = EncodeJpeg(frame, quality);
    bytes = jpg.size();
    benchmark::DoNotOptimize(jpg.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_EncodeJpeg)->Arg(85)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rover::dashboard

BENCHMARK_MAIN();
