// Steady-state rendering performs no heap allocation (renderer.hpp's promise):
// this executable links the counting operator new/delete of tests/support
// (rover::alloc_counter) and brackets Render() calls after a warm-up frame,
// for every panel configuration the tests know (test_states.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "alloc_counter.hpp"
#include "rover/dashboard/renderer.hpp"
#include "test_states.hpp"

namespace rover::dashboard {
namespace {

using rover::testing::AllocationCount;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

TEST(RendererAllocations, CountingOperatorNewSeesTestAllocations) {
  const long before = AllocationCount();
  rover::testing::AllocateOnceForTheCounter();  // the counter works, so a zero below means something
  EXPECT_EQ(AllocationCount() - before, 1);
}

/// Changes what a live run changes between frames (history, numbers, clock,
/// pitch, sigma bands), as frame i of a run.
void Advance(DashboardInput& in, History& history, int i) {
  const double t = history.empty() ? 100.0 : history.back().t_s + 0.02;
  history.Push({t, 0.7 + 0.01 * std::sin(i), 0.9 + 0.01 * std::cos(i)});
  in.wall_ns += 20'000'000;
  in.state.seq += 1;
  in.state.position_w_m.x += 0.003;
  if (std::isfinite(in.state.orientation_wb.w)) {
    in.state.orientation_wb = dashboard::testing::PitchQuat((-2.0 + 0.5 * std::sin(i)) * kDeg);
  }
  in.state.front.alpha_rad += 0.2 * kDeg;
  in.state.wheel_rate_measured_radps[static_cast<std::size_t>(i % 6)] += 0.05;
  in.state.confidence.pod_slip_mps[static_cast<std::size_t>(i % 3)] = 0.01 * i;
  in.state.confidence.gamma_sigma_rad[static_cast<std::size_t>(i % 3)] = (1.0 + 0.5 * i) * kDeg;
  in.state.command_age_s = 0.01 + 0.001 * i;
  in.link.state_age_s = 0.005 + 0.001 * i;
  in.link.commands_sent += 1;
  if (in.prediction.has_prediction) {
    in.prediction.age_s += 0.02;
    in.prediction.seq += 1;
    if (in.prediction.n_samples > 0)
      in.prediction.samples[static_cast<std::size_t>(i) % in.prediction.n_samples].stability -= 0.01;
    if (in.prediction.n_risers > 0) in.prediction.risers[0].distance_m -= 0.005;
  }
}

/// Renders `frames` frames after one warm-up frame and returns the
/// allocations counted inside Render() per frame.
double AllocationsPerFrame(DashboardInput in, History& history, int frames) {
  DashboardRenderer renderer;
  (void)renderer.Render(in);  // warm-up: the point buffers grow to the terrain's and the timeline's size
  long total = 0;
  for (int i = 0; i < frames; ++i) {
    Advance(in, history, i);
    const long before = AllocationCount();
    const cv::Mat& img = renderer.Render(in);
    total += AllocationCount() - before;
    EXPECT_FALSE(img.empty());
  }
  return static_cast<double>(total) / frames;
}

class SteadyState : public ::testing::TestWithParam<std::string> {};

// The promise of renderer.hpp, for each configuration on its own.
TEST_P(SteadyState, FramesDoNotAllocate) {
  History history;
  for (const auto& c : dashboard::testing::AllConfigurations(history)) {
    if (c.name != GetParam()) continue;
    const double per_frame = AllocationsPerFrame(c.input, history, 20);
    RecordProperty("allocations_per_frame", std::to_string(per_frame));
    EXPECT_EQ(per_frame, 0.0) << per_frame << " allocations per frame in '" << c.name << "'";
    return;
  }
  FAIL() << "no configuration '" << GetParam() << "'";
}

INSTANTIATE_TEST_SUITE_P(EveryConfiguration, SteadyState,
                         ::testing::Values("sample", "nodata", "uncertain", "slipping", "estop_singular",
                                           "stale", "no_description", "nan_fields", "lost_contact", "stopped",
                                           "prediction_critical", "prediction_invalid", "prediction_stale"));

TEST(RendererAllocations, EveryConfigurationIsCovered) {
  History history;
  EXPECT_EQ(dashboard::testing::AllConfigurations(history).size(), 13u)
      << "add the new configuration to SteadyState's list";
}

// A live operator switches between states (a pod starts slipping, the link
// goes stale, the state stops): once each has been drawn, switching does not
// allocate either.
TEST(RendererAllocations, SwitchingBetweenConfigurationsDoesNotAllocate) {
  History history;
  auto configs = dashboard::testing::AllConfigurations(history);
  DashboardRenderer renderer;
  for (const auto& c : configs) (void)renderer.Render(c.input);
  const long before = AllocationCount();
  for (int round = 0; round < 3; ++round) {
    for (std::size_t k = 0; k < configs.size(); ++k) {
      Advance(configs[k].input, history, round * 10 + static_cast<int>(k));
      (void)renderer.Render(configs[(k * 7 + static_cast<std::size_t>(round)) % configs.size()].input);
    }
  }
  EXPECT_EQ(AllocationCount() - before, 0);
}

// A longer, denser timeline costs no allocation once drawn.
TEST(RendererAllocations, LongHistoryDoesNotAllocate) {
  History long_history(6000);
  DashboardInput in = dashboard::testing::StepClimbInput(long_history);
  for (int i = 0; i < 4000; ++i) {
    long_history.Push({long_history.back().t_s + 0.005, 0.7, 0.9});  // 4x denser timeline
  }
  in.history = &long_history;
  EXPECT_EQ(AllocationsPerFrame(in, long_history, 5), 0.0);
}

}  // namespace
}  // namespace rover::dashboard
