// Inverse velocity model: paper eq. 10 on flat ground (MODEL.md check 1), singular
// configurations, and the saturation rule.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "rover/model/model.hpp"
#include "test_util.hpp"
#include "rover/common/units.hpp"

namespace rover::model {
namespace {

TEST(InverseModel, FlatGroundTanLambdaOfDefaultGeometry) {
  const Geometry g;
  EXPECT_NEAR(FlatTanLambda(g, kFrontPod), -0.12 / 0.55, 1e-15);
  EXPECT_NEAR(FlatTanLambda(g, kRearPod), +0.12 / 0.55, 1e-15);
  EXPECT_NEAR(FlatA0(g), 0.12, 1e-15);
  // The same from the general reciprocal system: W4j = (0,0,0, c, 0, s)lambda_j.
  const ReciprocalSystem rs = ComputeReciprocalSystem(g, Configuration{});
  EXPECT_NEAR(rs.D(1, 5) / rs.D(1, 3), -0.12 / 0.55, 1e-14);
  EXPECT_NEAR(rs.D(5, 5) / rs.D(5, 3), +0.12 / 0.55, 1e-14);
  EXPECT_NEAR(rs.b_diag(1), 0.55 / std::hypot(0.55, 0.12), 1e-14);  // B = cos(lambda1)
  EXPECT_NEAR(rs.D(3, 1), -0.12, 1e-14);                            // W40 moment about y: -a0
}

TEST(InverseModel, FlatGroundMatchesPaperEq10) {
  const Geometry g;
  std::mt19937 rng(31);
  const double tan1 = -0.12 / 0.55;
  const double tan2 = +0.12 / 0.55;
  const double a0 = 0.12;
  const double R = 0.24;
  const double d = 0.30;
  for (int n = 0; n < 100; ++n) {
    const double vx = testing::Uniform(&rng, -1, 1);
    const double vz = testing::Uniform(&rng, -0.2, 0.2);
    const double wy = testing::Uniform(&rng, -0.5, 0.5);
    const double wz = testing::Uniform(&rng, -1, 1);
    const Twist V(Eigen::Vector3d(0, wy, wz), Eigen::Vector3d(vx, 0, vz));
    const InverseResult inv = InverseVelocity(g, Configuration{}, V, 0.0);
    ASSERT_FALSE(inv.singular);
    // q_a = (wz1, vx1, wz0, vx0, wz2, vx2), closed form in our signs.
    Vector6 qa_expected;
    qa_expected << wz, vx + tan1 * vz, wz, vx - a0 * wy, wz, vx + tan2 * vz;
    EXPECT_TRUE(inv.qa.isApprox(qa_expected, 1e-13)) << inv.qa.transpose();
    WheelRates expected;
    for (int blk = 0; blk < 3; ++blk) {
      expected(2 * blk) = (d * qa_expected(2 * blk) + qa_expected(2 * blk + 1)) / R;       // right
      expected(2 * blk + 1) = (-d * qa_expected(2 * blk) + qa_expected(2 * blk + 1)) / R;  // left
    }
    EXPECT_TRUE(inv.wheel_rates_radps.isApprox(expected, 1e-13));
    EXPECT_TRUE(PlanarFlatWheelRates(g, vx, vz, wy, wz).isApprox(expected, 1e-13));
    // Lateral rate and roll rate are not controllable: they change nothing.
    const Twist V_extra(Eigen::Vector3d(0.7, wy, wz), Eigen::Vector3d(vx, 0.4, vz));
    EXPECT_TRUE(
        InverseVelocity(g, Configuration{}, V_extra, 0.0).wheel_rates_radps.isApprox(expected, 1e-13));
    EXPECT_DOUBLE_EQ(inv.saturation_scale, 1.0);
    EXPECT_EQ(inv.d_rank, 4);
  }
}

TEST(InverseModel, PlanarClosedFormIncludesPivotOffsets) {
  std::mt19937 rng(32);
  Geometry g;
  g.front.p_OJ_B = Eigen::Vector3d(0.2, 0.0, 0.05);
  g.rear.p_OJ_B = Eigen::Vector3d(-0.15, 0.0, -0.03);
  for (int n = 0; n < 20; ++n) {
    const double vx = testing::Uniform(&rng, -1, 1);
    const double vz = testing::Uniform(&rng, -0.2, 0.2);
    const double wy = testing::Uniform(&rng, -0.5, 0.5);
    const double wz = testing::Uniform(&rng, -1, 1);
    const Twist V(Eigen::Vector3d(0, wy, wz), Eigen::Vector3d(vx, 0, vz));
    EXPECT_TRUE(InverseVelocity(g, Configuration{}, V, 0.0)
                    .wheel_rates_radps.isApprox(PlanarFlatWheelRates(g, vx, vz, wy, wz), 1e-12));
  }
}

TEST(InverseModel, SingularConfigurationIsReportedNotDividedThrough) {
  const Geometry g;
  for (double gamma_deg : {-90.0, -89.9, 90.0}) {
    Configuration c;
    c.front.gamma_rad = gamma_deg * testing::kPi / 180.0;  // cos(gamma1) -> 0: B(0,0) -> 0
    const Twist V(Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(0.3, 0, 0));
    const InverseResult inv = InverseVelocity(g, c, V, 0.0);
    EXPECT_TRUE(inv.singular) << gamma_deg;
    EXPECT_EQ(inv.singular_rows & 0x1, 0x1) << gamma_deg;  // row wz1
    EXPECT_LT(inv.b_min_abs, 2e-3);
    EXPECT_EQ(inv.qa(0), 0.0);  // zeroed, not D.V / ~0
    EXPECT_TRUE(inv.wheel_rates_radps.allFinite());
    EXPECT_LT(inv.wheel_rates_radps.cwiseAbs().maxCoeff(), 10.0);
    // The other rows are still the regular solution.
    EXPECT_NEAR(inv.qa(2), 0.5, 1e-12);
    EXPECT_NEAR(inv.qa(3), 0.3, 1e-12);
  }
}

// The damped inverse (ModelOptions::b_damping): through the singularity at
// gamma1 = -90 deg the wheel rates stay bounded and change continuously; away from it
// (|B_ii| >= 2 lambda) it is the raw inverse.
TEST(InverseModel, DampedInverseIsBoundedAndContinuousThroughASingularity) {
  const Geometry g;
  ModelOptions damped;
  damped.b_damping = 0.1;
  const Twist V(Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(0.3, 0, 0));
  double prev_qa0 = std::numeric_limits<double>::quiet_NaN();
  double raw_max = 0.0;
  for (double gamma_deg = -60.0; gamma_deg >= -120.0; gamma_deg -= 0.05) {
    Configuration c;
    c.front.gamma_rad = gamma_deg * testing::kPi / 180.0;
    const InverseResult raw = InverseVelocity(g, c, V, 0.0);
    const InverseResult inv = InverseVelocity(g, c, V, 0.0, damped);
    raw_max = std::max(raw_max, std::abs(raw.qa(0)));
    ASSERT_TRUE(inv.wheel_rates_radps.allFinite());
    // |qa0| <= 0.58 / lambda * |(D V)_0|, and (D V)_0 <= 0.5 here.
    EXPECT_LE(std::abs(inv.qa(0)), 0.58 / 0.1 * 0.5 + 1e-9) << gamma_deg;
    if (std::abs(inv.b_diag(0)) >= 0.2) {
      EXPECT_DOUBLE_EQ(inv.qa(0), raw.qa(0)) << gamma_deg;
    }
    if (!std::isnan(prev_qa0)) {
      EXPECT_LT(std::abs(inv.qa(0) - prev_qa0), 0.05) << gamma_deg;
    }
    prev_qa0 = inv.qa(0);
  }
  EXPECT_GT(raw_max, 20.0);  // the raw inverse does jump: 0.5 / ~0.01 near the tolerance
}

TEST(InverseModel, LambdaSingularityOfRollingRowIsReported) {
  // B44 = cos(lambda1) -> 0 when the line G1 J1 is normal to x_K1: put the pivot right
  // above the front axle.
  Geometry g;
  g.front.p_JC_P = Eigen::Vector3d(0.0, 0.0, -0.3);
  g.front.p_OJ_B = Eigen::Vector3d(0.55, 0.0, 0.42);
  const InverseResult inv =
      InverseVelocity(g, Configuration{}, Twist(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.5, 0, 0)), 0.0);
  EXPECT_TRUE(inv.singular);
  EXPECT_EQ(inv.singular_rows & 0x2, 0x2);
  EXPECT_EQ(inv.qa(1), 0.0);
  EXPECT_TRUE(inv.wheel_rates_radps.allFinite());
}

TEST(InverseModel, SaturationScalesAllWheelsAndKeepsTwistDirection) {
  std::mt19937 rng(33);
  const Geometry g;
  const double limit = 4.0;
  for (int n = 0; n < 100; ++n) {
    const Configuration c = n == 0 ? Configuration{} : testing::RandomConfiguration(&rng, g);
    Twist V(Vector6(testing::RandomVector6(&rng, 1.0)));
    // Scale the command so that its unsaturated peak wheel rate is 2.5x the limit.
    V.coeffs() *= 2.5 * limit / InverseVelocity(g, c, V, 0.0).wheel_rates_radps.cwiseAbs().maxCoeff();
    const InverseResult free_run = InverseVelocity(g, c, V, 0.0);
    const InverseResult inv = InverseVelocity(g, c, V, limit);
    const double peak = free_run.wheel_rates_radps.cwiseAbs().maxCoeff();
    ASSERT_GT(peak, limit);  // the random twists are large enough to saturate
    EXPECT_TRUE(inv.saturated);
    EXPECT_NEAR(inv.saturation_scale, limit / peak, 1e-15);
    EXPECT_NEAR(inv.wheel_rates_radps.cwiseAbs().maxCoeff(), limit, 1e-12);
    EXPECT_TRUE(inv.wheel_rates_radps.isApprox(inv.saturation_scale * free_run.wheel_rates_radps, 1e-14));
    // The realised twist (forward model) is the command scaled: same direction.
    const ForwardResult fwd_free = ForwardVelocity(g, c, free_run.wheel_rates_radps);
    const ForwardResult fwd = ForwardVelocity(g, c, inv.wheel_rates_radps);
    EXPECT_TRUE(fwd.V_WB_B.coeffs().isApprox(inv.saturation_scale * fwd_free.V_WB_B.coeffs(), 1e-10));
    const double cos_angle = fwd.V_WB_B.coeffs().normalized().dot(fwd_free.V_WB_B.coeffs().normalized());
    EXPECT_NEAR(cos_angle, 1.0, 1e-12);
  }
}

TEST(InverseModel, NonFiniteInputGivesZeroRatesAndIsFlagged) {
  const double nan = std::nan("");
  InverseResult inv = InverseVelocity(Geometry{}, Configuration{},
                                      Twist(Eigen::Vector3d(0, 0, nan), Eigen::Vector3d(0.5, 0, 0)), 8.0);
  EXPECT_TRUE(inv.invalid_input);
  EXPECT_TRUE(inv.singular);
  EXPECT_TRUE(inv.wheel_rates_radps.isZero(0.0));
  Configuration c;
  c.front.gamma_rad = std::numeric_limits<double>::infinity();
  inv = InverseVelocity(Geometry{}, c, Twist(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.5, 0, 0)), 8.0);
  EXPECT_TRUE(inv.invalid_input);
  EXPECT_TRUE(inv.wheel_rates_radps.isZero(0.0));
}

TEST(InverseModel, SmallCommandIsNotSaturated) {
  const Twist V(Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d(0.2, 0, 0));
  const InverseResult inv = InverseVelocity(Geometry{}, Configuration{}, V, 8.0);
  EXPECT_FALSE(inv.saturated);
  EXPECT_DOUBLE_EQ(inv.saturation_scale, 1.0);
}

TEST(InverseModel, AlongCentralGroundTurnsTheSagittalVelocityOntoXK0) {
  const Twist V(Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(0.3, 0.05, 0.0));
  Configuration cfg;
  // Flat (gamma0 = 0): unchanged.
  EXPECT_LT((AlongCentralGround(cfg, V).coeffs() - V.coeffs()).norm(), 1e-15);
  // A level body on a 15 deg up-slope: gamma0 = -15 deg (nose-up ground), x_K0 =
  // Ry(gamma0) x = (cos 15, 0, sin 15): forward becomes up the slope, same speed.
  cfg.gamma0_rad = rover::DegToRad(-15.0);
  const Twist U = AlongCentralGround(cfg, V);
  const Eigen::Vector3d x_K0 =
      Eigen::AngleAxisd(cfg.gamma0_rad, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(U.linear().x(), 0.3 * x_K0.x(), 1e-15);
  EXPECT_NEAR(U.linear().z(), 0.3 * x_K0.z(), 1e-15);
  EXPECT_GT(U.linear().z(), 0.0);
  EXPECT_DOUBLE_EQ(U.linear().y(), 0.05);
  EXPECT_LT((U.angular() - V.angular()).norm(), 1e-15);
  EXPECT_NEAR(U.linear().norm(), V.linear().norm(), 1e-15);
  // A commanded vertical rate goes along the contact normal z_K0.
  const Twist W(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 0.0, 0.1));
  const Eigen::Vector3d z_K0 =
      Eigen::AngleAxisd(cfg.gamma0_rad, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitZ();
  EXPECT_LT((AlongCentralGround(cfg, W).linear() - 0.1 * z_K0).norm(), 1e-15);
}

}  // namespace
}  // namespace rover::model
