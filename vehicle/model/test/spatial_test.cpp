// Twist/wrench algebra: adjoint identities and the invariance of the reciprocal product.
#include <gtest/gtest.h>

#include <limits>

#include "rover/model/spatial.hpp"
#include "test_util.hpp"

namespace rover::model {
namespace {

// Products of a few O(1) matrices: 1e-12 leaves a wide margin over double rounding.
constexpr double kProductTol = 1e-12;

TEST(Spatial, TwistAndWrenchAreAngularFirst) {
  const Twist V(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(V.coeffs()(0), 1.0);
  EXPECT_EQ(V.angular().z(), 3.0);
  EXPECT_EQ(V.linear().x(), 4.0);
  const Wrench F(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 2, 0));
  EXPECT_EQ(F.angular().x(), 1.0);
  EXPECT_EQ(F.linear().y(), 2.0);
  EXPECT_DOUBLE_EQ(ReciprocalProduct(Wrench(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6)), V),
                   1 + 4 + 9 + 16 + 25 + 36);
}

TEST(Spatial, NamedAxesReadTheHalvesTheyName) {
  Twist V(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(V[kWx], 1.0);
  EXPECT_EQ(V[kWz], 3.0);
  EXPECT_EQ(V[kVx], 4.0);
  EXPECT_EQ(V[kVz], 6.0);
  V[kVy] = -5.0;
  EXPECT_EQ(V.linear().y(), -5.0);
  EXPECT_STREQ(kTwistAxisNames[kVy], "vy");
  const Wrench F(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 2, 0));
  EXPECT_EQ(F[kMx], 1.0);
  EXPECT_EQ(F[kFy], 2.0);
}

TEST(Spatial, ZeroMeansExactlyZeroAndNaNIsNotFinite) {
  Twist V = Twist::Zero();
  EXPECT_TRUE(V.isExactlyZero());
  V[kWz] = 1e-300;  // a tiny command is still a command
  EXPECT_FALSE(V.isExactlyZero());
  EXPECT_TRUE(V.allFinite());
  EXPECT_NE(V, Twist::Zero());
  V.setZero();
  EXPECT_EQ(V, Twist::Zero());
  const Twist no_data = Twist::Constant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(no_data.allFinite());
  EXPECT_FALSE(no_data.isExactlyZero());
}

TEST(Spatial, RotYIsRightHandedNoseDown) {
  const Eigen::Vector3d x = RotY(0.3) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x.z(), -std::sin(0.3), kProductTol);  // nose goes down for positive angle
}

TEST(Spatial, AdjointOfCompositionIsProductOfAdjoints) {
  std::mt19937 rng(11);
  for (int n = 0; n < 50; ++n) {
    const RigidTransform X_AB = testing::RandomTransform(&rng);
    const RigidTransform X_BC = testing::RandomTransform(&rng);
    EXPECT_TRUE(Adjoint(X_AB * X_BC).isApprox(Adjoint(X_AB) * Adjoint(X_BC), kProductTol));
    EXPECT_TRUE(AdjointDual(X_AB * X_BC).isApprox(AdjointDual(X_AB) * AdjointDual(X_BC), kProductTol));
    EXPECT_TRUE((Adjoint(X_AB) * Adjoint(X_AB.inverse())).isApprox(Matrix6::Identity(), kProductTol));
    EXPECT_TRUE(AdjointDual(X_AB).isApprox(Adjoint(X_AB).inverse().transpose(), 1e-10));
  }
}

TEST(Spatial, TransformMatchesAdjointMatrices) {
  std::mt19937 rng(12);
  for (int n = 0; n < 50; ++n) {
    const RigidTransform X_AB = testing::RandomTransform(&rng);
    const Twist V_B(testing::RandomVector6(&rng, 1.0));
    const Wrench F_B(testing::RandomVector6(&rng, 1.0));
    EXPECT_TRUE(Transform(X_AB, V_B).coeffs().isApprox(Adjoint(X_AB) * V_B.coeffs(), kProductTol));
    EXPECT_TRUE(Transform(X_AB, F_B).coeffs().isApprox(AdjointDual(X_AB) * F_B.coeffs(), kProductTol));
  }
}

TEST(Spatial, ReciprocalProductIsFrameInvariant) {
  std::mt19937 rng(13);
  for (int n = 0; n < 100; ++n) {
    const RigidTransform X_AB = testing::RandomTransform(&rng);
    const Twist V_B(testing::RandomVector6(&rng, 1.0));
    const Wrench F_B(testing::RandomVector6(&rng, 1.0));
    const double p_B = ReciprocalProduct(F_B, V_B);
    const double p_A = ReciprocalProduct(Transform(X_AB, F_B), Transform(X_AB, V_B));
    EXPECT_NEAR(p_A, p_B, 1e-12 * (1.0 + std::abs(p_B)) * 10.0);
  }
}

TEST(Spatial, ShiftedWrenchKeepsPowerOfTwistShiftedTheSameWay) {
  // A force through the point Q has no moment about Q.
  const Eigen::Vector3d p_OQ(0.3, -0.2, 0.5);
  const Wrench F_O = ForceWrench(Eigen::Vector3d(1, 2, 3), p_OQ);
  EXPECT_TRUE(ShiftWrench(F_O, p_OQ).angular().isZero(kProductTol));
  // A rotation about an axis through Q is reciprocal to any force through Q.
  EXPECT_NEAR(ReciprocalProduct(F_O, RevoluteTwist(Eigen::Vector3d(0, 0.6, 0.8), p_OQ)), 0.0, kProductTol);
}

}  // namespace
}  // namespace rover::model

namespace rover::model {
namespace {

TEST(Spatial, RotXRotYMatchAngleAxis) {
  for (double a : {-2.0, -0.3, 0.0, 0.7, 3.0}) {
    EXPECT_TRUE(RotY(a).isApprox(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(), 1e-15));
    EXPECT_TRUE(RotX(a).isApprox(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(), 1e-15));
  }
}

}  // namespace
}  // namespace rover::model
