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

TEST(DeadReckoning, TheEstimatedTiltSetsPitchAndRollAndTheClimb) {
  // Up a 15 deg ramp (nose up: pitch -15 deg in the + nose-down convention), turning
  // slowly: the height gained is the distance times sin 15 deg, the heading the turn.
  DeadReckoning ramp;
  const double pitch_rad = DegToRad(-15.0);
  for (int i = 0; i < 500; ++i) {
    OdometryInput in = In(0.4, 0.0, 0.02);
    in.tilt_valid = true;
    in.body_pitch_rad = pitch_rad;
    ramp.Update(in);
  }
  EXPECT_NEAR(ramp.position_m().z(), 4.0 * std::sin(DegToRad(15.0)), 1e-9);
  EXPECT_NEAR(ramp.position_m().x(), 4.0 * std::cos(DegToRad(15.0)), 1e-9);
  const Eigen::Vector3d x_W = ramp.orientation() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::asin(x_W.z()), DegToRad(15.0), 1e-9);
  // A yaw rate about the tilted body's z turns the heading by its W-vertical part.
  DeadReckoning turn;
  for (int i = 0; i < 100; ++i) {
    OdometryInput in = In(0.0, 0.1, 0.02);
    in.tilt_valid = true;
    in.body_pitch_rad = pitch_rad;
    turn.Update(in);
  }
  const Eigen::Vector3d heading = turn.orientation() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(heading.y(), heading.x()), 0.2 * std::cos(pitch_rad), 1e-6);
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

TEST(WheelOdometry, AcrossAStallTheWheelsCarryThePositionNotTheNewestVelocity) {
  // 1 s at 0.3 m/s at 50 Hz on the fused velocity, then one interval of 0.9 s (a stalled
  // driver) over which the rover braked and rolled 0.06 m: the newest fused velocity,
  // at rest, says nothing of those 0.06 m, the wheel increments do.
  const model::Geometry geometry;
  WheelOdometry odometry(geometry);
  WheelOdometry::Sample sample;
  sample.tilt_valid = true;
  sample.velocity_valid = true;
  const double rate_radps = 0.3 / geometry.wheel_radius_m;
  for (int k = 0; k <= 50; ++k) {
    sample.wheel_stamp_s = 0.02 * k;
    sample.wheel_angle_rad.fill(rate_radps * sample.wheel_stamp_s);
    sample.v_O_H_mps = {0.3, 0.0};
    odometry.Update(sample);
  }
  EXPECT_NEAR(odometry.dead_reckoning().position_m().x(), 0.3, 1e-9);
  sample.wheel_stamp_s += 0.9;
  for (double& angle : sample.wheel_angle_rad) angle += 0.06 / geometry.wheel_radius_m;
  sample.v_O_H_mps = {0.0, 0.0};
  odometry.Update(sample);
  EXPECT_NEAR(odometry.dead_reckoning().position_m().x(), 0.36, 1e-6);
  // Back at the state rate, the fused velocity again.
  sample.wheel_stamp_s += 0.02;
  for (double& angle : sample.wheel_angle_rad) angle += 0.1 * 0.02 / geometry.wheel_radius_m;
  sample.v_O_H_mps = {0.2, 0.0};
  odometry.Update(sample);
  EXPECT_NEAR(odometry.dead_reckoning().position_m().x(), 0.36 + 0.2 * 0.02, 1e-6);
}

}  // namespace
}  // namespace rover::ros
