// Forward model: round trip with the inverse model (MODEL.md check 6) and the slip
// residual.
#include <gtest/gtest.h>

#include "rover/model/model.hpp"
#include "test_util.hpp"

namespace rover::model {
namespace {

TEST(ForwardModel, FlatRoundTripReturnsCommandedTwistWithZeroResidual) {
  std::mt19937 rng(41);
  const Geometry g;
  for (int n = 0; n < 100; ++n) {
    const Twist V(Eigen::Vector3d(0, testing::Uniform(&rng, -0.5, 0.5), testing::Uniform(&rng, -1, 1)),
                  Eigen::Vector3d(testing::Uniform(&rng, -1, 1), 0, testing::Uniform(&rng, -0.2, 0.2)));
    const InverseResult inv = InverseVelocity(g, Configuration{}, V, 0.0);
    const ForwardResult fwd = ForwardVelocity(g, Configuration{}, inv.wheel_rates_radps);
    EXPECT_EQ(fwd.rank, 4);  // vx, vz, wy, wz
    // SVD-based least squares of O(1) values: 1e-12 absolute.
    EXPECT_LT((fwd.V_WB_B.coeffs() - V.coeffs()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT(fwd.residual_norm, 1e-12);
  }
}

TEST(ForwardModel, RandomConfigurationRoundTripOverControllableSubspace) {
  std::mt19937 rng(42);
  for (int n = 0; n < 200; ++n) {
    const Geometry g = n % 2 == 0 ? Geometry{} : testing::RandomGeometry(&rng);
    const Configuration c = testing::RandomConfiguration(&rng, g);
    // A controllable twist: the forward model's own projection of a random one.
    const ReciprocalSystem rs = ComputeReciprocalSystem(g, c);
    const Twist V_any(testing::RandomVector6(&rng, 1.0));
    const InverseResult inv_any = InverseVelocity(g, rs, V_any, 0.0);
    const Twist V = ForwardVelocity(g, rs, inv_any.wheel_rates_radps).V_WB_B;
    const InverseResult inv = InverseVelocity(g, rs, V, 0.0);
    ASSERT_FALSE(inv.singular);
    const ForwardResult fwd = ForwardVelocity(g, rs, inv.wheel_rates_radps);
    EXPECT_LT((fwd.V_WB_B.coeffs() - V.coeffs()).cwiseAbs().maxCoeff(), 1e-10) << "sample " << n;
    EXPECT_LT(fwd.residual_norm, 1e-10);
    // And the inverse of the projection reproduces the original wheel rates: the
    // projection only removed the part the wheels cannot produce.
    EXPECT_TRUE(inv.wheel_rates_radps.isApprox(inv_any.wheel_rates_radps, 1e-9));
  }
}

TEST(ForwardModel, InconsistentWheelRatesGiveTwoDimensionalSlipResidualOnFlatGround) {
  const Geometry g;
  const Twist V(Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(0.5, 0, 0));
  WheelRates w = InverseVelocity(g, Configuration{}, V, 0.0).wheel_rates_radps;
  w(0) += 0.5;  // the front right wheel spins faster than the motion allows
  const ForwardResult fwd = ForwardVelocity(g, Configuration{}, w);
  EXPECT_GT(fwd.residual_norm, 1e-3);
  // Flat: the three yaw rows wz1 = wz0 = wz2 are redundant; the residual lies in the
  // two-dimensional left null space of D, i.e. it has no component along range(D).
  const ReciprocalSystem rs = ComputeReciprocalSystem(g, Configuration{});
  EXPECT_LT((rs.D.transpose() * fwd.residual).norm(), 1e-12);
  EXPECT_NEAR(fwd.residual(0) + fwd.residual(2) + fwd.residual(4), 0.0, 1e-12);
  EXPECT_NEAR(fwd.residual(1), 0.0, 1e-12);
  EXPECT_NEAR(fwd.residual(3), 0.0, 1e-12);
  EXPECT_NEAR(fwd.residual(5), 0.0, 1e-12);
}

}  // namespace
}  // namespace rover::model
