// Every wire type survives a CDR serialize/deserialize round trip through the
// generated type support, with every field set to a distinct non-default value,
// and the DDS type names are exactly the ones topics.hpp promises.
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <random>
#include <string>

#include "foxglove_msgsPubSubTypes.h"
#include "geometry_msgsPubSubTypes.h"
#include "rover/idl/topics.hpp"
#include "rover_msgsPubSubTypes.h"

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

template <class PubSubT>
typename PubSubT::type RoundTrip(const typename PubSubT::type& in) {
  PubSubT support;
  const uint32_t size = support.getSerializedSizeProvider(const_cast<typename PubSubT::type*>(&in))();
  SerializedPayload_t payload(size);
  EXPECT_TRUE(support.serialize(const_cast<typename PubSubT::type*>(&in), &payload));
  EXPECT_GT(payload.length, 4u);
  // The first two bytes are the encapsulation id: CDR little endian (0x0001) here.
  EXPECT_EQ(payload.data[0], 0x00);
  EXPECT_EQ(payload.data[1], 0x01);
  typename PubSubT::type out;
  EXPECT_TRUE(support.deserialize(&payload, &out));
  return out;
}

class Filler {
 public:
  double D() { return std::uniform_real_distribution<double>(-100.0, 100.0)(rng_); }
  int64_t I() { return std::uniform_int_distribution<int64_t>(1, int64_t{1} << 62)(rng_); }
  std::string S() { return "id-" + std::to_string(I() % 100000); }
  void V(rover::msg::Vector3& v) {
    v.x(D());
    v.y(D());
    v.z(D());
  }
  void T(rover::msg::BodyTwist& t) {
    V(t.angular_radps());
    V(t.linear_mps());
  }
  template <std::size_t N>
  void A(std::array<double, N>& a) {
    for (auto& x : a) x = D();
  }
  void Pod(rover::msg::EndPodEstimate& p) {
    p.alpha_rad(D());
    p.beta_rad(D());
    p.gamma_rad(D());
    p.alpha_rate_radps(D());
    p.beta_rate_radps(D());
    A(p.covariance());
    p.gamma_variance_rad2(D());
    p.in_contact(true);
  }
  void Imu(rover::msg::ImuSample& s) {
    s.valid(true);
    V(s.gyro_radps());
    V(s.accel_mps2());
    s.integrals_valid(true);
    V(s.gyro_integral_rad());
    V(s.accel_integral_mps());
  }
  void PodGeom(rover::msg::PodGeometry& g) {
    V(g.pivot_b_m());
    V(g.axle_pod_m());
    g.mass_kg(D());
  }

 private:
  std::mt19937_64 rng_{20261213};
};

TEST(CdrRoundTrip, RosTwistKeepsEveryField) {
  geometry_msgs::msg::dds_::Twist_ in;
  in.linear().x(1.5);
  in.linear().y(-2.5);
  in.linear().z(3.25);
  in.angular().x(-0.5);
  in.angular().y(0.75);
  in.angular().z(-1.125);
  EXPECT_EQ(RoundTrip<geometry_msgs::msg::dds_::Twist_PubSubType>(in), in);
}

TEST(CdrRoundTrip, CommandAndEstop) {
  Filler f;
  rover::msg::BodyTwistCommand cmd;
  cmd.vehicle_id(f.S());
  cmd.stamp_ns(f.I());
  cmd.seq(static_cast<uint64_t>(f.I()));
  cmd.operator_id(f.S());
  f.T(cmd.twist());
  cmd.enable(true);
  EXPECT_EQ(RoundTrip<rover::msg::BodyTwistCommandPubSubType>(cmd), cmd);

  rover::msg::EmergencyStop stop;
  stop.vehicle_id(f.S());
  stop.stamp_ns(f.I());
  stop.seq(7);
  stop.operator_id(f.S());
  stop.engaged(true);
  stop.reason("operator pressed stop");
  EXPECT_EQ(RoundTrip<rover::msg::EmergencyStopPubSubType>(stop), stop);
}

TEST(CdrRoundTrip, VehicleStateKeepsEveryField) {
  Filler f;
  rover::msg::VehicleState s;
  s.vehicle_id(f.S());
  s.stamp_ns(f.I());
  s.seq(42);
  s.mode(rover::msg::MODE_DEGRADED);
  s.mode_detail("near singular");
  s.singular(true);
  s.b_min_abs(f.D());
  s.d_condition(f.D());
  f.T(s.commanded_twist());
  f.T(s.limited_twist());
  f.T(s.measured_twist());
  s.slip_residual(f.D());
  s.saturation_scale(f.D());
  f.A(s.wheel_rate_command_radps());
  f.A(s.wheel_rate_measured_radps());
  f.Pod(s.front());
  f.Pod(s.rear());
  s.gamma0_rad(f.D());
  s.sigma(f.D());
  s.sigma_c(f.D());
  auto& t = s.traction();
  t.wheel_torque_limit_nm(f.D());
  f.A(t.force_semi_axes_n());
  f.A(t.force_axes_b());
  f.A(t.moment_semi_axes_nm());
  f.A(t.moment_axes_b());
  f.A(t.sagittal_semi_axes_n());
  t.sagittal_major_angle_rad(f.D());
  s.climb_step_height_m(f.D());
  s.climb_margin(f.D());
  f.V(s.position_w_m());
  s.orientation_wb().w(f.D());
  s.orientation_wb().x(f.D());
  s.orientation_wb().y(f.D());
  s.orientation_wb().z(f.D());
  s.command_age_s(f.D());
  s.command_source("rover/cmd");
  s.last_command_seq(99);
  s.estop_latched(true);
  EXPECT_EQ(RoundTrip<rover::msg::VehicleStatePubSubType>(s), s);
}

TEST(CdrRoundTrip, DescriptionDiagnosticsAndPlantTypes) {
  Filler f;
  rover::msg::VehicleDescription d;
  d.vehicle_id(f.S());
  d.stamp_ns(f.I());
  d.model_name("roburoc-like");
  d.wheel_radius_m(f.D());
  d.half_track_m(f.D());
  f.V(d.central_axle_b_m());
  d.central_mass_kg(f.D());
  f.PodGeom(d.front());
  f.PodGeom(d.rear());
  d.friction_mu(f.D());
  d.wheel_rate_limit_radps(f.D());
  d.wheel_torque_limit_nm(f.D());
  f.A(d.max_linear_mps());
  f.A(d.max_angular_radps());
  f.A(d.max_linear_accel_mps2());
  f.A(d.max_linear_decel_mps2());
  f.A(d.max_angular_accel_radps2());
  d.loop_rate_hz(100);
  d.state_rate_hz(50);
  d.cmd_timeout_s(0.25);
  d.plant("sim");
  d.terrain_name("step");
  d.terrain_x_m({0.0, 1.0, 1.0, 3.0});
  d.terrain_z_m({0.0, 0.0, 0.4, 0.4});
  EXPECT_EQ(RoundTrip<rover::msg::VehicleDescriptionPubSubType>(d), d);

  rover::msg::Diagnostics g;
  g.vehicle_id(f.S());
  g.stamp_ns(f.I());
  g.seq(3);
  g.loop_rate_hz(100);
  g.period_p50_s(f.D());
  g.period_p99_s(f.D());
  g.period_max_s(f.D());
  g.compute_p50_s(f.D());
  g.compute_p99_s(f.D());
  g.compute_max_s(f.D());
  g.cycles(1000);
  g.missed_deadlines(2);
  g.command_rate_hz(50);
  g.rejected_nonfinite(1);
  g.clamped_out_of_range(2);
  g.rejected_stale(3);
  g.rejected_old_seq(4);
  g.ignored_other_vehicle(5);
  g.estop_events(6);
  g.watchdog_trips(7);
  rover::msg::DiagnosticValue kv;
  kv.key("plant");
  kv.value("sim");
  g.values({kv, kv});
  EXPECT_EQ(RoundTrip<rover::msg::DiagnosticsPubSubType>(g), g);

  rover::msg::WheelCommand w;
  w.vehicle_id(f.S());
  w.stamp_ns(f.I());
  w.seq(11);
  w.enable(true);
  f.A(w.wheel_rate_radps());
  EXPECT_EQ(RoundTrip<rover::msg::WheelCommandPubSubType>(w), w);

  rover::msg::SensorFrame s;
  s.vehicle_id(f.S());
  s.stamp_ns(f.I());
  s.seq(12);
  f.Imu(s.imu_body());
  f.Imu(s.imu_front());
  f.Imu(s.imu_rear());
  f.A(s.wheel_angle_rad());
  f.A(s.wheel_rate_radps());
  s.wheels_valid(true);
  s.joint_encoders_valid({true, false});
  f.A(s.joint_alpha_rad());
  f.A(s.joint_beta_rad());
  EXPECT_EQ(RoundTrip<rover::msg::SensorFramePubSubType>(s), s);
}

TEST(CdrRoundTrip, FoxgloveCompressedImage) {
  foxglove::CompressedImage img;
  img.timestamp().sec(1'765'000'000u);
  img.timestamp().nsec(123'456'789u);
  img.frame_id("dashboard");
  img.format("jpeg");
  std::vector<uint8_t> bytes(1000);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<uint8_t>(i * 7u);
  img.data(bytes);
  EXPECT_EQ(RoundTrip<foxglove::CompressedImagePubSubType>(img), img);
}

TEST(TypeNames, GeneratedNamesMatchTheTopicTable) {
  EXPECT_EQ(geometry_msgs::msg::dds_::Twist_PubSubType().getName(), rover::topics::kCmdVel.type_name);
  EXPECT_EQ(rover::msg::BodyTwistCommandPubSubType().getName(), rover::topics::kRoverCmd.type_name);
  EXPECT_EQ(rover::msg::EmergencyStopPubSubType().getName(), rover::topics::kEstop.type_name);
  EXPECT_EQ(rover::msg::VehicleStatePubSubType().getName(), rover::topics::kState.type_name);
  EXPECT_EQ(rover::msg::VehicleDescriptionPubSubType().getName(), rover::topics::kDescription.type_name);
  EXPECT_EQ(rover::msg::DiagnosticsPubSubType().getName(), rover::topics::kDiagnostics.type_name);
  EXPECT_EQ(rover::msg::WheelCommandPubSubType().getName(), rover::topics::kWheelCmd.type_name);
  EXPECT_EQ(rover::msg::SensorFramePubSubType().getName(), rover::topics::kSensors.type_name);
  EXPECT_EQ(foxglove::CompressedImagePubSubType().getName(), rover::topics::kDashboardImage.type_name);
  EXPECT_EQ(rover::msg::SimTruthPubSubType().getName(), rover::topics::kSimTruth.type_name);
  EXPECT_TRUE(rover::msg::SimTruthPubSubType().m_isGetKeyDefined);
  // Keyed per-vehicle types expose a key; the ROS type does not.
  EXPECT_TRUE(rover::msg::VehicleStatePubSubType().m_isGetKeyDefined);
  EXPECT_FALSE(geometry_msgs::msg::dds_::Twist_PubSubType().m_isGetKeyDefined);
}

}  // namespace
