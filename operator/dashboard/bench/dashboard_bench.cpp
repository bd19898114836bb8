// One 1280x720 dashboard frame (target <= 5 ms median) and its PNG / JPEG
// encodes; the renderer's text and shapes against OpenCV's drawing of the same
// (the reference, measured in the same run).
#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

#include "../src/glyphs.hpp"
#include "../src/raster.hpp"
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

void BM_RenderEveryConfiguration(benchmark::State& state) {
  History history;
  const auto configs = testing::AllConfigurations(history);
  DashboardRenderer renderer;
  for (auto _ : state) {
    for (const auto& c : configs) benchmark::DoNotOptimize(renderer.Render(c.input).data);
  }
  state.counters["frames"] = static_cast<double>(configs.size());
}
BENCHMARK(BM_RenderEveryConfiguration)->Unit(benchmark::kMillisecond);

// The strings of one frame's estimator panel, ten times (~60 strings).
constexpr const char* kTexts[] = {"estimate +/- 1 sigma [deg]",
                                  "alpha",
                                  "beta",
                                  "gamma",
                                  "slip",
                                  "contact",
                                  "-20.0 +/- 0.60",
                                  "+1.0 +/- 1.10",
                                  "-40.0 +/- 2.00",
                                  "+0.040"};

void BM_TextOpenCvReference(benchmark::State& state) {
  cv::Mat img(720, 1280, CV_8UC3, cv::Scalar(36, 36, 36));
  for (auto _ : state) {
    for (int k = 0; k < 6; ++k) {
      for (const char* t : kTexts) {
        cv::putText(img, t, {20 + 100 * k, 40 + 30 * k}, cv::FONT_HERSHEY_SIMPLEX, 0.42,
                    cv::Scalar(225, 225, 225), 1, cv::LINE_AA);
      }
    }
    benchmark::DoNotOptimize(img.data);
  }
}
BENCHMARK(BM_TextOpenCvReference)->Unit(benchmark::kMicrosecond);

void BM_TextGlyphCache(benchmark::State& state) {
  cv::Mat img(720, 1280, CV_8UC3, cv::Scalar(36, 36, 36));
  const auto& glyphs = render_detail::GlyphCache::Instance();
  for (auto _ : state) {
    for (int k = 0; k < 6; ++k) {
      for (const char* t : kTexts) {
        glyphs.Draw(img, t, {20 + 100 * k, 40 + 30 * k}, 0.42, 1, cv::Scalar(225, 225, 225));
      }
    }
    benchmark::DoNotOptimize(img.data);
  }
}
BENCHMARK(BM_TextGlyphCache)->Unit(benchmark::kMicrosecond);

// The side view's shapes: three wheels (disc + ring), two thick pod lines,
// an arrow, the two ellipses.
void BM_ShapesOpenCvReference(benchmark::State& state) {
  cv::Mat img(420, 752, CV_8UC3, cv::Scalar(36, 36, 36));
  for (auto _ : state) {
    for (int k = 0; k < 3; ++k) {
      cv::circle(img, {200 + 120 * k, 220}, 55, cv::Scalar(70, 70, 70), cv::FILLED, cv::LINE_AA);
      cv::circle(img, {200 + 120 * k, 220}, 55, cv::Scalar(200, 200, 200), 2, cv::LINE_AA);
    }
    cv::line(img, {320, 240}, {200, 220}, cv::Scalar(200, 200, 200), 7, cv::LINE_AA);
    cv::line(img, {320, 240}, {440, 170}, cv::Scalar(200, 200, 200), 7, cv::LINE_AA);
    cv::arrowedLine(img, {480, 240}, {520, 190}, cv::Scalar(80, 230, 80), 2, cv::LINE_AA, 0, 0.25);
    cv::ellipse(img, cv::RotatedRect({320.f, 240.f}, {228.f, 90.f}, -27.f), cv::Scalar(255, 0, 255), 2,
                cv::LINE_AA);
    cv::ellipse(img, cv::RotatedRect({320.f, 240.f}, {180.f, 45.f}, 18.f), cv::Scalar(255, 255, 0), 1,
                cv::LINE_AA);
    benchmark::DoNotOptimize(img.data);
  }
}
BENCHMARK(BM_ShapesOpenCvReference)->Unit(benchmark::kMicrosecond);

void BM_ShapesRaster(benchmark::State& state) {
  cv::Mat img(420, 752, CV_8UC3, cv::Scalar(36, 36, 36));
  render_detail::RasterScratch scratch(752, 420);
  render_detail::Raster r(img, scratch);
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  for (auto _ : state) {
    for (int k = 0; k < 3; ++k) {
      r.Disc(cv::Point2d(200 + 120 * k, 220), 55.0, cv::Scalar(70, 70, 70));
      r.Ring(cv::Point2d(200 + 120 * k, 220), 55.0, 2.0, cv::Scalar(200, 200, 200));
    }
    r.Line({320, 240}, {200, 220}, 7.0, cv::Scalar(200, 200, 200));
    r.Line({320, 240}, {440, 170}, 7.0, cv::Scalar(200, 200, 200));
    r.Arrow({480, 240}, {520, 190}, 2.0, cv::Scalar(80, 230, 80), 0.25);
    r.Ellipse({320, 240}, 114.0, 45.0, 27.0 * kDeg, 2.0, cv::Scalar(255, 0, 255));
    r.Ellipse({320, 240}, 90.0, 22.5, -18.0 * kDeg, 1.0, cv::Scalar(255, 255, 0));
    benchmark::DoNotOptimize(img.data);
  }
}
BENCHMARK(BM_ShapesRaster)->Unit(benchmark::kMicrosecond);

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
