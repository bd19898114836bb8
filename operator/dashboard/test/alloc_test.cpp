// Steady-state rendering performs no heap allocation (renderer.hpp's promise):
// this executable replaces the global operator new/delete with counting
// versions (the same counter as vehicle/model/test/alloc_test.cpp; the four
// replacement functions below are all there is to swap for a shared one) and
// brackets Render() calls after a warm-up frame.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "rover/dashboard/renderer.hpp"
#include "test_states.hpp"

namespace {
std::atomic<long> g_allocations{0};
int* volatile g_sink = nullptr;  // volatile: the compiler may not elide new/delete
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace rover::dashboard {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

TEST(RendererAllocations, CountingOperatorNewSeesTestAllocations) {
  const long before = g_allocations.load();
  g_sink = new int(3);  // the counter works, so a zero below means something
  delete g_sink;
  EXPECT_EQ(g_allocations.load() - before, 1);
}

/// Renders `frames` frames after one warm-up frame, changing what a live run
/// changes between frames (history, numbers, clock, pitch), and returns the
/// allocations counted inside Render() per frame.
double AllocationsPerFrame(DashboardInput in, History& history, int frames) {
  DashboardRenderer renderer;
  (void)renderer.Render(in);  // warm-up: first-use setup may allocate
  long total = 0;
  for (int i = 0; i < frames; ++i) {
    const double t = history.back().t_s + 0.02;
    history.Push({t, 0.7 + 0.01 * std::sin(i), 0.9 + 0.01 * std::cos(i)});
    in.wall_ns += 20'000'000;
    in.state.seq += 1;
    in.state.position_w_m.x += 0.003;
    in.state.orientation_wb = testing::PitchQuat((-2.0 + 0.5 * std::sin(i)) * kDeg);
    in.state.front.alpha_rad += 0.2 * kDeg;
    in.state.wheel_rate_measured_radps[i % 6] += 0.05;
    in.state.confidence.pod_slip_mps[i % 3] = 0.01 * i;
    in.state.confidence.gamma_sigma_rad[i % 3] = (1.0 + 0.5 * i) * kDeg;
    in.link.state_age_s = 0.005 + 0.001 * i;
    const long before = g_allocations.load();
    const cv::Mat& img = renderer.Render(in);
    total += g_allocations.load() - before;
    EXPECT_FALSE(img.empty());
  }
  return static_cast<double>(total) / frames;
}

// The promise of renderer.hpp. Not met yet: OpenCV's drawing primitives
// allocate scratch on every call (putText 1, polylines/fillConvexPoly 1, an
// anti-aliased circle, ellipse or thick line 16, a thick anti-aliased
// polyline 8 per vertex): about 3800 allocations per frame, all inside
// OpenCV. Disabled until the renderer draws text and anti-aliased shapes
// itself; run with --gtest_also_run_disabled_tests to see the count.
TEST(RendererAllocations, DISABLED_SteadyStateFramesDoNotAllocate) {
  History history;
  const DashboardInput in = testing::StepClimbInput(history);
  const double per_frame = AllocationsPerFrame(in, history, 20);
  RecordProperty("allocations_per_frame", std::to_string(per_frame));
  EXPECT_EQ(per_frame, 0.0) << per_frame << " allocations per frame";
}

TEST(RendererAllocations, DISABLED_DegradedAndNoDataFramesDoNotAllocateEither) {
  History history;
  DashboardInput in = testing::StepClimbInput(history);
  in.state.mode = Mode::kDegraded;
  in.state.confidence.estimate_uncertain = true;
  in.state.confidence.pod_slipping = {true, false, true};
  in.state.sigma = kNoData;
  in.state.wheel_rate_measured_radps[2] = kNoData;
  in.description.terrain_x_m.clear();
  in.description.terrain_z_m.clear();
  const double per_frame = AllocationsPerFrame(in, history, 10);
  EXPECT_EQ(per_frame, 0.0) << per_frame << " allocations per frame";
}

// What holds today: the renderer's own buffers are reused, so a frame's
// allocations do not grow with the timeline's length (the timeline used to
// copy every sample into a fresh vector) and repeat exactly frame after frame.
TEST(RendererAllocations, FrameAllocationsDoNotGrowWithHistoryAndRepeat) {
  History short_history(1500);
  DashboardInput in = testing::StepClimbInput(short_history);
  const double with_1000 = AllocationsPerFrame(in, short_history, 5);
  History long_history(6000);
  DashboardInput in_long = testing::StepClimbInput(long_history);
  for (int i = 0; i < 4000; ++i) {
    long_history.Push({long_history.back().t_s + 0.005, 0.7, 0.9});  // 4x denser timeline
  }
  in_long.history = &long_history;
  const double with_5000 = AllocationsPerFrame(in_long, long_history, 5);
  RecordProperty("allocations_per_frame", std::to_string(with_1000));
  EXPECT_EQ(with_1000, with_5000);
  EXPECT_GT(with_1000, 0.0) << "drop this test once the disabled zero tests pass";
}

}  // namespace
}  // namespace rover::dashboard
