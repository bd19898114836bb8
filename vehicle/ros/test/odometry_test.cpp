#include "rover/ros/odometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include "rover/common/units.hpp"

namespace rover::ros {
namespace {

OdometryInput In(double vx, double wz, double dt, double slip = 0.0) {
  OdometryInput in;
  in.V_WB_B = model::Twist(Eigen::Vector3d(0, 0, wz), Eigen::Vector3d(vx, 0, 0));
  in.dt_s = dt;
  in.slip_residual_mps = slip;
  return in;
}

TEST(DeadReckoning, StraightLineAndFullCircle) {
  DeadReckoning straight;
  for (int i = 0; i < 500; ++i) straight.Update(In(0.4, 0.0, 0.02));
  EXPECT_NEAR(straight.position_m().x(), 4.0, 1e-9);
  EXPECT_NEAR(straight.position_m().y(), 0.0, 1e-12);
  EXPECT_NEAR(straight.distance_m(), 4.0, 1e-9);

  // One full circle of radius 1 m at 50 Hz: back at the start to well under a millimetre.
  DeadReckoning circle;
  const double wz = 0.5, v = 0.5, T = 2 * rover::kPi / wz;
  const int n = static_cast<int>(std::lround(T / 0.02));
  for (int i = 0; i < n; ++i) circle.Update(In(v, wz, T / n));
  EXPECT_LT(circle.position_m().norm(), 1e-3);
  EXPECT_NEAR(circle.distance_m(), 2 * rover::kPi, 1e-3);
}

TEST(DeadReckoning, CovarianceGrowsWithDistanceAndMoreWithSlip) {
  DeadReckoning calm, slipping;
  double last = 0.0;
  for (int i = 0; i < 100; ++i) {
    calm.Update(In(0.5, 0.0, 0.02));
    slipping.Update(In(0.5, 0.0, 0.02, 0.1));
    EXPECT_GT(calm.PoseCovariance()(0, 0), last);
    last = calm.PoseCovariance()(0, 0);
  }
  EXPECT_GT(slipping.PoseCovariance()(0, 0), calm.PoseCovariance()(0, 0));
  EXPECT_GT(slipping.PoseCovariance()(5, 5), calm.PoseCovariance()(5, 5));
  EXPECT_GT(slipping.TwistCovariance()(0, 0), calm.TwistCovariance()(0, 0));
  // Symmetric, non-negative diagonal.
  const auto P = slipping.PoseCovariance();
  EXPECT_TRUE(P.isApprox(P.transpose()));
  EXPECT_GE(P.diagonal().minCoeff(), 0.0);
}

TEST(DeadReckoning, BadInputKeepsThePose) {
  DeadReckoning d;
  d.Update(In(0.5, 0.0, 0.1));
  d.Update(In(std::nan(""), 0.0, 0.1));
  d.Update(In(0.5, 0.0, -0.1));
  d.Update(In(0.5, 0.0, 0.0));
  EXPECT_NEAR(d.position_m().x(), 0.05, 1e-12);
}

}  // namespace
}  // namespace rover::ros
