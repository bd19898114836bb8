// The vehicle's IDL conversions: what the estimator and the simulator produce reaches
// the wire (VehicleState's confidence fields, rt/rover/sim/truth), in the wire's pod
// order and sign conventions, through a CDR round trip of the generated type support.
#include "convert.hpp"

#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "rover/sim/simulator.hpp"
#include "rover/sim/terrain.hpp"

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

TEST(vehicle_Convert, SimTruthCarriesThePlantsTruthWithThePairedStampAndSeq) {
  VehicleConfig config;
  config.vehicle_id = "rover7";
  sim::SimOptions so;
  so.geometry = config.geometry;
  so.course = sim::BuiltinCourse("step40").value();
  sim::Simulator sim(so);
  // Equal wheel rates over the riser: the pods slip and the central pod lifts.
  bool checked_slip = false;
  bool checked_lifted = false;
  for (int k = 0; k < 1400 && !(checked_slip && checked_lifted); ++k) {
    ASSERT_EQ(sim.Step(model::WheelRates::Constant(1.25), 0.005), sim::StepStatus::kOk);
    const sim::GroundTruth& t = sim.Truth();
    msg::SimTruth out;
    ToIdl(config, t, 1000 + k, static_cast<uint64_t>(k), &out);
    const msg::SimTruth w = RoundTrip<msg::SimTruthPubSubType>(out);
    ASSERT_EQ(w.vehicle_id(), "rover7");
    ASSERT_EQ(w.stamp_ns(), 1000 + k);
    ASSERT_EQ(w.seq(), static_cast<uint64_t>(k));
    ASSERT_DOUBLE_EQ(w.sim_time_s(), t.time_s);
    ASSERT_DOUBLE_EQ(w.front().alpha_rad(), t.config.front.alpha_rad);
    ASSERT_DOUBLE_EQ(w.front().beta_rad(), t.config.front.beta_rad);
    ASSERT_DOUBLE_EQ(w.front().gamma_rad(), t.config.front.gamma_rad);
    ASSERT_DOUBLE_EQ(w.rear().gamma_rad(), t.config.rear.gamma_rad);
    ASSERT_DOUBLE_EQ(w.gamma0_rad(), t.config.gamma0_rad);
    ASSERT_DOUBLE_EQ(w.course_x_m(), t.course_x_m);
    ASSERT_DOUBLE_EQ(w.position_w_m().x(), t.X_WB.translation().x());
    ASSERT_DOUBLE_EQ(w.position_w_m().z(), t.X_WB.translation().z());
    const Eigen::Quaterniond q(w.orientation_wb().w(), w.orientation_wb().x(), w.orientation_wb().y(),
                               w.orientation_wb().z());
    ASSERT_LT((q.toRotationMatrix() - t.X_WB.rotation()).norm(), 1e-12);
    ASSERT_DOUBLE_EQ(w.twist().angular_radps().y(), t.w_WB_B.y());
    ASSERT_DOUBLE_EQ(w.twist().linear_mps().x(), t.v_WO_B.x());
    ASSERT_DOUBLE_EQ(w.twist().linear_mps().z(), t.v_WO_B.z());
    // [front, central, rear] on the wire, [central, front, rear] in the simulator; the
    // wire's slip is the state's convention (wheels minus axle).
    const std::size_t sim_pod[3] = {1, 0, 2};
    for (std::size_t k3 = 0; k3 < 3; ++k3) {
      ASSERT_EQ(w.in_contact()[k3], t.in_contact[sim_pod[k3]]);
      ASSERT_DOUBLE_EQ(w.pod_slip_mps()[k3], -t.slip[sim_pod[k3]].longitudinal_mps);
      ASSERT_DOUBLE_EQ(w.pod_yaw_slip_radps()[k3], t.slip[sim_pod[k3]].yaw_radps);
    }
    for (int i = 0; i < 6; ++i) {
      ASSERT_DOUBLE_EQ(w.no_slip_wheel_rate_radps()[static_cast<std::size_t>(i)],
                       t.no_slip_wheel_rates_radps(i));
    }
    if (std::abs(t.slip[1].longitudinal_mps) > 0.05) checked_slip = true;
    if (!t.in_contact[0]) {
      EXPECT_FALSE(w.in_contact()[1]);
      EXPECT_GT(w.central_clearance_m(), 0.0);
      checked_lifted = true;
    }
  }
  EXPECT_TRUE(checked_slip);
  EXPECT_TRUE(checked_lifted);
}

}  // namespace
}  // namespace rover::vehicle
