// The vehicle's IDL conversions: what the estimator produces reaches the wire
// (VehicleState's confidence fields, the frame its estimate saw, the odometry's pose),
// in the wire's pod order and sign conventions, through a CDR round trip of the
// generated type support.
#include "convert.hpp"

#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

namespace rover::vehicle {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

template <class PubSubT>
typename PubSubT::type RoundTrip(const typename PubSubT::type& in) {
  PubSubT support;
  auto* data = const_cast<typename PubSubT::type*>(&in);
  SerializedPayload_t payload(support.getSerializedSizeProvider(data)());
  EXPECT_TRUE(support.serialize(data, &payload));
  typename PubSubT::type out;
  EXPECT_TRUE(support.deserialize(&payload, &out));
  return out;
}

TEST(vehicle_Convert, StateCarriesSlipSigmaAndUncertaintyInTheWireOrder) {
  VehicleConfig config;
  CycleOutput c;
  // The estimator's order is [central, front, rear]; the wire's [front, central, rear].
  c.estimate.slip_mps = {0.11, -0.22, 0.33};
  c.estimate.slipping = {true, false, true};
  c.estimate.gamma_sigma_rad = {0.01, 0.02, 0.03};
  c.estimate_uncertain = true;
  msg::VehicleState state;
  ToIdl(config, c, StateExtras{123, 7, nullptr}, &state);
  const msg::VehicleState wire = RoundTrip<msg::VehicleStatePubSubType>(state);
  EXPECT_EQ(wire.stamp_ns(), 123);
  EXPECT_EQ(wire.seq(), 7u);
  EXPECT_DOUBLE_EQ(wire.pod_slip_mps()[0], -0.22);
  EXPECT_DOUBLE_EQ(wire.pod_slip_mps()[1], 0.11);
  EXPECT_DOUBLE_EQ(wire.pod_slip_mps()[2], 0.33);
  EXPECT_FALSE(wire.pod_slipping()[0]);
  EXPECT_TRUE(wire.pod_slipping()[1]);
  EXPECT_TRUE(wire.pod_slipping()[2]);
  EXPECT_DOUBLE_EQ(wire.gamma_sigma_rad()[0], 0.02);
  EXPECT_DOUBLE_EQ(wire.gamma_sigma_rad()[1], 0.01);
  EXPECT_DOUBLE_EQ(wire.gamma_sigma_rad()[2], 0.03);
  EXPECT_TRUE(wire.estimate_uncertain());
  c.estimate_uncertain = false;
  ToIdl(config, c, StateExtras{124, 8, nullptr}, &state);
  EXPECT_FALSE(RoundTrip<msg::VehicleStatePubSubType>(state).estimate_uncertain());
}

TEST(vehicle_Convert, StateNamesItsSensorFrameAndCarriesTheOdometrysPose) {
  VehicleConfig config;
  CycleOutput c;
  c.sensor_seq = 4242;
  c.sensor_stamp_s = 1766393621.25;
  ros::DeadReckoning odometry;
  ros::OdometryInput in;
  in.V_WB_B = model::Twist(Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d(0.5, 0, 0));
  in.dt_s = 1.0;
  odometry.Update(in);
  msg::VehicleState state;
  ToIdl(config, c, StateExtras{123, 7, &odometry}, &state);
  const msg::VehicleState wire = RoundTrip<msg::VehicleStatePubSubType>(state);
  EXPECT_EQ(wire.sensor_seq(), 4242u);
  EXPECT_NEAR(static_cast<double>(wire.sensor_stamp_ns() - 1766393621250000000LL), 0.0, 500.0);
  EXPECT_DOUBLE_EQ(wire.position_w_m().x(), odometry.position_m().x());
  EXPECT_DOUBLE_EQ(wire.position_w_m().y(), odometry.position_m().y());
  EXPECT_GT(wire.position_w_m().x(), 0.4);
  EXPECT_DOUBLE_EQ(wire.orientation_wb().z(), odometry.orientation().z());
  EXPECT_DOUBLE_EQ(wire.orientation_wb().w(), odometry.orientation().w());
  // Without odometry the pose is the identity, never the truth.
  ToIdl(config, c, StateExtras{124, 8, nullptr}, &state);
  EXPECT_EQ(state.position_w_m().x(), 0.0);
  EXPECT_EQ(state.orientation_wb().w(), 1.0);
}

}  // namespace
}  // namespace rover::vehicle
