// The force-angle measure on hand-checked support polygons.
#include "rover/assist/stability.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rover::assist {
namespace {

std::array<Eigen::Vector3d, kMaxContacts> Box(double half_length_m, double half_width_m) {
  // Six wheels: three axles, both sides, in no particular order.
  return {Eigen::Vector3d(half_length_m, -half_width_m, 0.0),
          Eigen::Vector3d(-half_length_m, half_width_m, 0.0),
          Eigen::Vector3d(0.0, half_width_m, 0.0),
          Eigen::Vector3d(half_length_m, half_width_m, 0.0),
          Eigen::Vector3d(0.0, -half_width_m, 0.0),
          Eigen::Vector3d(-half_length_m, -half_width_m, 0.0)};
}

TEST(ForceAngle, OnFlatGroundTheNarrowSideTipsFirstAtItsAngle) {
  const Eigen::Vector3d f(0.0, 0.0, -1470.0);
  const ForceAngleResult r = ForceAngle(Box(0.55, 0.30), 6, Eigen::Vector3d(0.0, 0.0, 0.24), f);
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.hull_size, 4);  // the central wheels lie on the side edges
  EXPECT_NEAR(r.angle_rad, std::atan2(0.30, 0.24), 1e-9);
  // theta |d| |f|: the arm is the half width.
  EXPECT_NEAR(r.measure, std::atan2(0.30, 0.24) * 0.30 * 1470.0, 1e-6);
}

TEST(ForceAngle, ASideSlopeTakesItsAngleOffAndBeyondTheEdgeItIsNegative) {
  const Eigen::Vector3d com(0.0, 0.0, 0.24);
  for (const double slope_deg : {10.0, 30.0, 45.0}) {
    const double s = slope_deg * M_PI / 180.0;
    // Gravity tilted toward -y (the ground rolled by the slope).
    const Eigen::Vector3d f = 1470.0 * Eigen::Vector3d(0.0, -std::sin(s), -std::cos(s));
    const ForceAngleResult r = ForceAngle(Box(0.55, 0.30), 6, com, f);
    ASSERT_TRUE(r.valid);
    EXPECT_NEAR(r.angle_rad, std::atan2(0.30, 0.24) - s, 1e-9) << slope_deg;
  }
  const double s = 60.0 * M_PI / 180.0;  // beyond atan(0.30 / 0.24) = 51.3 deg
  const ForceAngleResult r =
      ForceAngle(Box(0.55, 0.30), 6, com, 1470.0 * Eigen::Vector3d(0.0, -std::sin(s), -std::cos(s)));
  EXPECT_LT(r.angle_rad, 0.0);
  EXPECT_LT(r.measure, 0.0);
}

TEST(ForceAngle, TooFewOrBadContactsAreNotValid) {
  const Eigen::Vector3d f(0.0, 0.0, -1.0);
  EXPECT_FALSE(ForceAngle(Box(0.5, 0.3), 2, Eigen::Vector3d::Zero(), f).valid);
  std::array<Eigen::Vector3d, kMaxContacts> line{};
  for (std::size_t i = 0; i < kMaxContacts; ++i)
    line[i] = Eigen::Vector3d(0.1 * static_cast<double>(i), 0, 0);
  EXPECT_FALSE(ForceAngle(line, 6, Eigen::Vector3d::Zero(), f).valid);
  std::array<Eigen::Vector3d, kMaxContacts> nan = Box(0.5, 0.3);
  nan[2].x() = std::nan("");
  EXPECT_FALSE(ForceAngle(nan, 6, Eigen::Vector3d::Zero(), f).valid);
  EXPECT_FALSE(ForceAngle(Box(0.5, 0.3), 6, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()).valid);
}

}  // namespace
}  // namespace rover::assist
