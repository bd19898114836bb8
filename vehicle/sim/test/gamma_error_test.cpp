#include "rover/sim/gamma_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rover/common/units.hpp"

namespace rover::sim {
namespace {

TEST(sim_GammaError, RmsPerPodOverInContactSamples) {
  GammaErrorAccumulator acc;
  // Pod 0: errors 3 and 4 deg -> RMS sqrt(12.5); pod 1 never in contact; pod 2 exact.
  acc.Add(0.00, {0.0, 0.1, 0.2}, {3.0 * kDegToRad, 0.5, 0.2}, {true, false, true});
  acc.Add(0.01, {0.0, 0.1, 0.2}, {-4.0 * kDegToRad, 0.5, 0.2}, {true, false, true});
  const GammaErrorSummary s = acc.Summary();
  EXPECT_NEAR(s.rms_deg[0], std::sqrt(12.5), 1e-9);
  EXPECT_NEAR(s.max_abs_deg[0], 4.0, 1e-9);
  EXPECT_EQ(s.samples[0], 2u);
  EXPECT_EQ(s.samples[1], 0u);
  EXPECT_EQ(s.rms_deg[1], 0.0);
  EXPECT_EQ(s.samples[2], 2u);
  EXPECT_NEAR(s.rms_deg[2], 0.0, 1e-12);
  EXPECT_EQ(s.updates, 2u);
}

TEST(sim_GammaError, ExcludesTenthOfASecondAfterATruthJumpBeyondTwentyDegrees) {
  GammaErrorAccumulator acc;
  const std::array<bool, 3> all{true, true, true};
  double t = 0.0;
  // 10 ms samples. Steady, error 1 deg.
  for (int k = 0; k < 10; ++k, t += 0.01) acc.Add(t, {0.0, 0.0, 0.0}, {kDegToRad, kDegToRad, kDegToRad}, all);
  // Pod 1's truth jumps by 30 deg (a riser); its estimate lags by 30 deg for 0.1 s,
  // then by 2 deg. Pod 2's truth moves by 15 deg: no jump, scored throughout.
  for (int k = 0; k < 20; ++k, t += 0.01) {
    const double lag = k < 10 ? 30.0 * kDegToRad : 2.0 * kDegToRad;
    acc.Add(t, {0.0, 30.0 * kDegToRad, 15.0 * kDegToRad},
            {kDegToRad, 30.0 * kDegToRad - lag, 15.0 * kDegToRad + kDegToRad}, all);
  }
  const GammaErrorSummary s = acc.Summary();
  EXPECT_EQ(s.jumps[0], 0u);
  EXPECT_EQ(s.jumps[1], 1u);
  EXPECT_EQ(s.jumps[2], 0u);
  EXPECT_EQ(s.excluded[1], 10u);  // t_jump .. t_jump + 0.09
  EXPECT_EQ(s.samples[1], 20u);
  EXPECT_NEAR(s.rms_deg[1], std::sqrt((10 * 1.0 + 10 * 4.0) / 20.0), 1e-9);
  EXPECT_NEAR(s.max_abs_deg[1], 2.0, 1e-9);
  EXPECT_EQ(s.samples[2], 30u);
  EXPECT_NEAR(s.rms_deg[2], 1.0, 1e-9);
  // A custom threshold above the jump scores it.
  GammaErrorAccumulator lenient(GammaErrorOptions{40.0 * kDegToRad, 0.1});
  lenient.Add(0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, all);
  lenient.Add(0.01, {0.0, 30.0 * kDegToRad, 0.0}, {0.0, 0.0, 0.0}, all);
  EXPECT_EQ(lenient.Summary().jumps[1], 0u);
  EXPECT_NEAR(lenient.Summary().max_abs_deg[1], 30.0, 1e-9);
}

TEST(sim_GammaError, JumpWhileLiftedStillExcludesTheTouchdown) {
  // The truth jumps while the pod is lifted; the first in-contact samples after it
  // are still within the exclusion window.
  GammaErrorAccumulator acc;
  acc.Add(0.00, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {false, true, true});
  acc.Add(0.01, {25.0 * kDegToRad, 0.0, 0.0}, {0.0, 0.0, 0.0}, {false, true, true});
  acc.Add(0.05, {25.0 * kDegToRad, 0.0, 0.0}, {0.0, 0.0, 0.0}, {true, true, true});
  acc.Add(0.11, {25.0 * kDegToRad, 0.0, 0.0}, {24.0 * kDegToRad, 0.0, 0.0}, {true, true, true});
  const GammaErrorSummary s = acc.Summary();
  EXPECT_EQ(s.jumps[0], 1u);
  EXPECT_EQ(s.excluded[0], 1u);
  EXPECT_EQ(s.samples[0], 1u);
  EXPECT_NEAR(s.rms_deg[0], 1.0, 1e-9);
}

TEST(sim_GammaError, WrapsAndIgnoresNonFinite) {
  GammaErrorAccumulator acc;
  const double pi = 3.14159265358979323846;
  // An estimate of -179 deg against a truth of +179 deg is 2 deg off, not 358.
  acc.Add(0.0, {179.0 * kDegToRad, std::numeric_limits<double>::quiet_NaN(), 0.0},
          {-179.0 * kDegToRad, 0.0, std::numeric_limits<double>::infinity()}, {true, true, true});
  const GammaErrorSummary s = acc.Summary();
  EXPECT_NEAR(s.rms_deg[0], 2.0, 1e-9);
  EXPECT_EQ(s.samples[1], 0u);
  EXPECT_EQ(s.samples[2], 0u);
  EXPECT_LT(s.rms_deg[0], pi);
}

}  // namespace
}  // namespace rover::sim
