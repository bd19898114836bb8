// Statics: power balance (MODEL.md check 4), sigma and sigma_c (check 3), ellipsoids,
// and the step-climb check of paper eq. 11.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>

#include "rover/model/model.hpp"
#include "test_util.hpp"

namespace rover::model {
namespace {

TEST(Statics, PowerBalanceOnRandomConfigurations) {
  std::mt19937 rng(51);
  for (int n = 0; n < 300; ++n) {
    const Geometry g = n % 2 == 0 ? Geometry{} : testing::RandomGeometry(&rng);
    const Configuration c = testing::RandomConfiguration(&rng, g);
    const Twist V(testing::RandomVector6(&rng, 1.0));
    const Vector6 tau = testing::RandomVector6(&rng, 20.0);
    const InverseResult inv = InverseVelocity(g, c, V, 0.0);
    const TractionResult tr = Traction(g, c, 40.0);
    ASSERT_FALSE(inv.singular || tr.singular);
    const double wheel_power = tau.dot(inv.wheel_rates_radps);
    const Wrench F_B(tr.G * tau);
    const double body_power = ReciprocalProduct(F_B, V);
    // Relative to the magnitude of the summed terms, so cancellation does not inflate it.
    const double scale = tau.cwiseAbs().dot(inv.wheel_rates_radps.cwiseAbs());
    EXPECT_NEAR(wheel_power, body_power, 1e-9 * scale) << "sample " << n;
  }
}

double PrintedSigmaC(double e1, double e2) {
  const double a = std::sin(e1) * std::cos(e2) - std::cos(e1) * std::sin(e2);
  return std::sqrt(a * a + std::sin(e1) * std::sin(e1) + std::sin(e2) * std::sin(e2));
}

TEST(Statics, SigmaCMatchesPrintedFormula) {
  std::mt19937 rng(52);
  for (int n = 0; n < 200; ++n) {
    const double e1 = testing::Uniform(&rng, -1.5, 1.5);
    const double e2 = testing::Uniform(&rng, -1.5, 1.5);
    EXPECT_NEAR(ContactDirectionIndex(e1, 0.0, e2), PrintedSigmaC(e1, e2), 1e-12);
  }
  EXPECT_NEAR(ContactDirectionIndex(0.0, 0.0, 0.0), 0.0, 1e-12);
}

TEST(Statics, TractionSigmaCUsesContactElevations) {
  std::mt19937 rng(53);
  const Geometry g;
  // Flat ground: all traction lines horizontal, sigma_c = 0.
  EXPECT_NEAR(Traction(g, Configuration{}, 40.0).sigma_c, 0.0, 1e-12);
  for (int n = 0; n < 50; ++n) {
    Configuration c;
    c.front = {testing::Uniform(&rng, -0.5, 0.5), 0.0, testing::Uniform(&rng, -1, 1)};
    c.rear = {testing::Uniform(&rng, -0.5, 0.5), 0.0, testing::Uniform(&rng, -1, 1)};
    // eps_j = elevation of x_Kj = -(alpha_j + gamma_j) (rotations about y nose-down).
    const double e1 = -(c.front.alpha_rad + c.front.gamma_rad);
    const double e2 = -(c.rear.alpha_rad + c.rear.gamma_rad);
    EXPECT_NEAR(Traction(g, c, 40.0).sigma_c, PrintedSigmaC(e1, e2), 1e-12);
  }
}

TEST(Statics, EllipsoidsAreTheSingularValuesOfTheForceAndMomentRows) {
  std::mt19937 rng(54);
  const Geometry g;
  const double tau_max = 40.0;
  for (int n = 0; n < 50; ++n) {
    const Configuration c = n == 0 ? Configuration{} : testing::RandomConfiguration(&rng, g);
    const TractionResult tr = Traction(g, c, tau_max);
    const Eigen::Matrix<double, 3, 6> Gf = tr.G.bottomRows<3>();
    const Eigen::Matrix<double, 3, 6> Gm = tr.G.topRows<3>();
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd_f(Gf, Eigen::ComputeThinU);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd_m(Gm);
    const double tol = 1e-9 * tau_max * svd_f.singularValues()(0);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(tr.force.semi_axes(k), tau_max * svd_f.singularValues()(k), tol);
      EXPECT_NEAR(tr.moment.semi_axes(k), tau_max * svd_m.singularValues()(k), tol);
      // Each axis is a unit vector that G_f G_f^T stretches by the squared semi-axis.
      const Eigen::Vector3d a = tr.force.axes.col(k);
      EXPECT_NEAR(a.norm(), 1.0, 1e-12);
      EXPECT_TRUE((tau_max * tau_max * Gf * Gf.transpose() * a)
                      .isApprox(tr.force.semi_axes(k) * tr.force.semi_axes(k) * a, 1e-8));
    }
    // Sagittal ellipse: area product = tau_max^2 * sigma (paper eq. 12).
    EXPECT_NEAR(tr.sagittal.semi_axes(0) * tr.sagittal.semi_axes(1), tau_max * tau_max * tr.sigma,
                1e-9 * tau_max * tau_max * (1.0 + tr.sigma));
    EXPECT_GE(tr.sagittal.semi_axes(0), tr.sagittal.semi_axes(1));
  }
}

TEST(Statics, FlatGroundSagittalEllipseIsHorizontal) {
  const TractionResult tr = Traction(Geometry{}, Configuration{}, 40.0);
  // Flat: traction mostly along x, the fz capacity coming only from the inclined G J
  // lines (lambda = -/+ 12.3 deg), so the major axis is horizontal and sigma > 0 while
  // sigma_c = 0 (the paper's contact-direction index ignores the pivot height).
  EXPECT_NEAR(tr.sagittal.major_axis_elevation_rad, 0.0, 1e-9);
  EXPECT_GT(tr.sigma, 0.0);
  EXPECT_GT(tr.sagittal.semi_axes(0), tr.sagittal.semi_axes(1));
}

TEST(Statics, SingularTractionIsFlaggedAndFinite) {
  Configuration c;
  c.front.gamma_rad = -testing::kPi / 2;
  const TractionResult tr = Traction(Geometry{}, c, 40.0);
  EXPECT_TRUE(tr.singular);
  EXPECT_TRUE(tr.G.allFinite());
  EXPECT_TRUE(std::isfinite(tr.sigma));
  EXPECT_TRUE(tr.force.semi_axes.allFinite());
}

TEST(StepClimb, DefaultGeometryMatchesPaperEq11) {
  const Geometry g;
  const ClimbLoads loads = DefaultClimbLoads(g);
  EXPECT_NEAR(loads.front_pod_load_n, 490.0, 1e-9);
  EXPECT_NEAR(loads.pushing_normal_load_n, 980.0, 1e-9);
  const ClimbCheck cc = StepClimb(g, 0.40, loads);
  EXPECT_NEAR(cc.h_m, 0.12, 1e-12);
  EXPECT_NEAR(cc.lever_l_m, 0.55, 1e-12);
  EXPECT_NEAR(cc.required_push_n, 453.7, 0.05);  // 490 * 0.55 / (0.6 * 0.79 + 0.12)
  EXPECT_NEAR(cc.available_push_n, 588.0, 1e-9);
  EXPECT_NEAR(cc.margin, 1.30, 0.01);
  EXPECT_TRUE(cc.climbable);
  EXPECT_TRUE(cc.eq11_valid);
}

TEST(StepClimb, LoadsAreParameters) {
  const Geometry g;
  ClimbLoads loads = DefaultClimbLoads(g);
  const double m0 = StepClimb(g, 0.40, loads).margin;
  loads.front_pod_load_n *= 2.0;  // twice the load on the front pod: twice the push
  const ClimbCheck heavy = StepClimb(g, 0.40, loads);
  EXPECT_NEAR(heavy.margin, m0 / 2.0, 1e-12);
  EXPECT_FALSE(heavy.climbable);
  loads = DefaultClimbLoads(g);
  loads.pushing_normal_load_n = 0.0;  // nothing pushes
  EXPECT_FALSE(StepClimb(g, 0.40, loads).climbable);
}

TEST(StepClimb, BadStepHeightIsNotClimbable) {
  const Geometry g;
  for (double h : {0.0, -0.1, std::nan("")}) {
    const ClimbCheck cc = StepClimb(g, h, DefaultClimbLoads(g));
    EXPECT_FALSE(cc.climbable);
    EXPECT_EQ(cc.margin, 0.0);
  }
}

// The rear pod meeting a riser with its pivot ahead and above (the front and central
// pods already up): moments about the pivot give (L - R) ft + |dz| fn = P L.
TEST(PodClimb, ARearPodMirrorsTheFrontPodAboutItsPivot) {
  const Geometry g;
  const ClimbLoads loads = PodClimbLoads(g, kRearPod);
  EXPECT_NEAR(loads.front_pod_load_n, 490.0, 1e-9);
  EXPECT_NEAR(loads.pushing_normal_load_n, 980.0, 1e-9);
  const double L = 0.487;
  const double dz = -0.28;  // the axle 0.28 m below the pivot
  const ClimbCheck cc = PodClimb(g, -L, dz, 0.40, loads);
  EXPECT_NEAR(cc.lever_l_m, L, 1e-12);
  EXPECT_NEAR(cc.h_m, dz, 1e-12);
  EXPECT_NEAR(cc.required_push_n, 490.0 * L / (0.6 * (L - 0.24) + 0.28), 1e-9);
  EXPECT_TRUE(cc.climbable);
  // The same pose mirrored (pivot behind the axle, the face ahead) is the front pod's
  // case with the friction's lever L + R.
  const ClimbCheck front = PodClimb(g, L, -dz, 0.40, loads);
  EXPECT_NEAR(front.required_push_n, 490.0 * L / (0.6 * (L + 0.24) + 0.28), 1e-9);
}

TEST(PodClimb, StepClimbIsTheFrontPodOnFlatGround) {
  const Geometry g;
  const ClimbCheck a = StepClimb(g, 0.40, DefaultClimbLoads(g));
  const ClimbCheck b = PodClimb(g, 0.55, 0.12, 0.40, PodClimbLoads(g, kFrontPod));
  EXPECT_DOUBLE_EQ(a.margin, b.margin);
  EXPECT_DOUBLE_EQ(a.h_m, b.h_m);
}

TEST(PodClimb, AnAxleAboveItsPivotNeedsNoPushAndABadPoseIsNotClimbable) {
  const Geometry g;
  const ClimbCheck above = PodClimb(g, 0.0, 0.12, 0.40, PodClimbLoads(g, kCentralPod));
  EXPECT_TRUE(std::isinf(above.margin));
  EXPECT_TRUE(above.climbable);
  // A rear axle far below its pivot's lever: the face's push turns the pod down.
  EXPECT_FALSE(PodClimb(g, -0.55, 0.30, 0.40, PodClimbLoads(g, kRearPod)).climbable);
  EXPECT_FALSE(PodClimb(g, std::nan(""), 0.1, 0.40, PodClimbLoads(g, kRearPod)).climbable);
}

}  // namespace
}  // namespace rover::model
