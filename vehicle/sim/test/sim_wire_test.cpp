// The simulator's truth and course on the wire (rover/sim/sim_wire.hpp).
#include "rover/sim/sim_wire.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace rover::sim {
namespace {

TEST(SimWire, TruthCarriesTheFramesStampAndSeqAndTheWiresPodOrder) {
  GroundTruth t;
  t.time_s = 12.5;
  t.X_WB.translation() = Eigen::Vector3d(1.0, 2.0, 3.0);
  t.X_WB.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.config.front = {0.1, 0.2, 0.3};
  t.config.rear = {-0.1, -0.2, -0.3};
  t.config.gamma0_rad = 0.05;
  t.in_contact = {false, true, true};  // [central, front, rear]
  t.slip[0].longitudinal_mps = 0.01;
  t.slip[1].longitudinal_mps = 0.02;
  t.slip[2].longitudinal_mps = 0.03;
  t.slip[1].yaw_radps = 0.4;
  t.central_clearance_m = 0.07;
  t.course_x_m = 4.5;
  t.w_WB_B = {0.0, 0.1, 0.2};
  t.v_WO_B = {0.5, 0.0, -0.1};
  for (int i = 0; i < 6; ++i) t.no_slip_wheel_rates_radps(i) = 1.0 + i;

  msg::SimTruth out;
  ToWire(t, "rover7", 1'700'000'000'123'456'789, 42, &out);
  EXPECT_EQ(out.vehicle_id(), "rover7");
  EXPECT_EQ(out.stamp_ns(), 1'700'000'000'123'456'789);
  EXPECT_EQ(out.seq(), 42u);
  EXPECT_EQ(out.sim_time_s(), 12.5);
  EXPECT_EQ(out.front().gamma_rad(), 0.3);
  EXPECT_EQ(out.rear().alpha_rad(), -0.1);
  EXPECT_EQ(out.gamma0_rad(), 0.05);
  // The wire's pod order is [front, central, rear]; slip is wheels minus axle.
  EXPECT_TRUE(out.in_contact()[0]);
  EXPECT_FALSE(out.in_contact()[1]);
  EXPECT_EQ(out.pod_slip_mps()[0], -0.02);
  EXPECT_EQ(out.pod_slip_mps()[1], -0.01);
  EXPECT_EQ(out.pod_slip_mps()[2], -0.03);
  EXPECT_EQ(out.pod_yaw_slip_radps()[0], 0.4);
  EXPECT_EQ(out.central_clearance_m(), 0.07);
  EXPECT_EQ(out.course_x_m(), 4.5);
  EXPECT_EQ(out.position_w_m().z(), 3.0);
  EXPECT_NEAR(out.orientation_wb().w(), std::cos(0.15), 1e-12);
  EXPECT_NEAR(out.orientation_wb().z(), std::sin(0.15), 1e-12);
  EXPECT_EQ(out.twist().angular_radps().z(), 0.2);
  EXPECT_EQ(out.twist().linear_mps().x(), 0.5);
  EXPECT_EQ(out.no_slip_wheel_rate_radps()[5], 6.0);
}

TEST(SimWire, TerrainIsRelativeToTheStart) {
  auto course = BuiltinCourse("step40");
  ASSERT_TRUE(course.ok()) << course.status().message();
  msg::TerrainProfile out;
  ToWire(*course, std::numeric_limits<double>::quiet_NaN(), "step40", "rover1", 5, &out);
  ASSERT_EQ(out.x_m().size(), course->left.size());
  ASSERT_EQ(out.z_m().size(), course->left.size());
  EXPECT_EQ(out.course(), "step40");
  EXPECT_EQ(out.vehicle_id(), "rover1");
  EXPECT_EQ(out.stamp_ns(), 5);
  for (std::size_t i = 0; i < out.x_m().size(); ++i) {
    EXPECT_DOUBLE_EQ(out.x_m()[i], course->left[i].x_m - course->start_x_m);
    EXPECT_EQ(out.z_m()[i], course->left[i].z_m);
  }
  // An explicit start wins; a second conversion replaces, not appends.
  ToWire(*course, 2.0, "step40", "rover1", 6, &out);
  ASSERT_EQ(out.x_m().size(), course->left.size());
  EXPECT_DOUBLE_EQ(out.x_m()[0], course->left[0].x_m - 2.0);
}

}  // namespace
}  // namespace rover::sim
