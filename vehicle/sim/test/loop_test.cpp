// Closing the loop with the kineto-static model (rover::model): the simulator is
// its independent check (it shares only the geometry data, not the screw model).
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <vector>

#include <Eigen/QR>

#include "rover/model/model.hpp"
#include "rover/model/screws.hpp"
#include "rover/sim/simulator.hpp"
#include "rover/common/units.hpp"

namespace rover::sim {
namespace {

constexpr double kDeg = rover::kDegToRad;

SimOptions Course(const char* name) {
  SimOptions o;
  UseCalibratedSensors(&o);
  o.course = BuiltinCourse(name).value();
  return o;
}

model::Twist BodyTwist(double vx, double wz) {
  return model::Twist(Eigen::Vector3d(0.0, 0.0, wz), Eigen::Vector3d(vx, 0.0, 0.0));
}

TEST(sim_Loop, FlatGroundBodyFollowsTheCommandedTwistWithinOnePercent) {
  struct Cmd {
    double vx, wz;
  };
  for (const Cmd c : {Cmd{0.3, 0.0}, Cmd{0.5, 0.3}, Cmd{0.2, -0.5}, Cmd{-0.3, 0.1}}) {
    Simulator sim(Course("flat"));
    const model::Geometry& g = sim.Options().geometry;
    for (int k = 0; k < 400; ++k) {
      const model::InverseResult inv =
          model::InverseVelocity(g, sim.Truth().config, BodyTwist(c.vx, c.wz), g.wheel_rate_limit_radps);
      ASSERT_FALSE(inv.singular);
      ASSERT_FALSE(inv.saturated);
      ASSERT_EQ(sim.Step(inv.wheel_rates_radps, 0.005), StepStatus::kOk);
    }
    const GroundTruth& t = sim.Truth();
    EXPECT_NEAR(t.v_WO_B.x(), c.vx, 0.01 * std::abs(c.vx)) << c.vx << " " << c.wz;
    EXPECT_NEAR(t.w_WB_B.z(), c.wz, 0.01 * std::abs(c.wz) + 1e-9) << c.vx << " " << c.wz;
    EXPECT_NEAR(t.yaw_rad, c.wz * 2.0, 0.01 * std::abs(c.wz * 2.0) + 1e-9);
    for (const PodSlip& s : t.slip) EXPECT_NEAR(s.longitudinal_mps, 0.0, 1e-6);
  }
}

// The model's forward velocity equation (MODEL.md "Forward model"), B Ja theta_dot = D V,
// with the model's own B and D, evaluated at the body twist the plant really performed:
// its residual is the model's kinematic (slip) inconsistency between the wheel rates and
// the motion. (ForwardVelocity()'s own least-squares residual is structurally zero here:
// for straight driving the three traction rows determine vx, vz, wy exactly.)
struct SlipResidual {
  double norm = 0.0;
  bool singular = false;
};
SlipResidual ModelSlipResidual(const model::Geometry& g, const model::Configuration& cfg,
                               const WheelRates& rates, const model::Twist& V_WB_B) {
  const model::ReciprocalSystem rs = model::ComputeReciprocalSystem(g, cfg);
  const Eigen::Matrix2d ja = model::MonocycleJacobian(g);
  model::Vector6 qa;
  for (int b = 0; b < 3; ++b) qa.segment<2>(2 * b) = ja * rates.segment<2>(2 * b);
  SlipResidual out;
  out.norm = (rs.b_diag.cwiseProduct(qa) - rs.D * V_WB_B.coeffs()).norm();
  out.singular = rs.b_diag.cwiseAbs().minCoeff() < 0.05;  // near a riser: B_ii -> 0
  return out;
}

struct ResidualStats {
  double max_true = 0.0;
  double rms_true = 0.0;
  double rms_wrong = 0.0;
  double median_twist_error = 0.0;
  double p99_twist_error = 0.0;
  int n = 0;
};

// Drives the course with the simulator's own no-slip rates (its geometry, not the
// model's screws) and feeds each step's rates to the model's forward velocity model,
// once with the true configuration and once with a deliberately wrong one.
ResidualStats ForwardResiduals(const char* course, const model::Configuration& error) {
  Simulator sim(Course(course));
  const model::Geometry& g = sim.Options().geometry;
  ResidualStats st;
  double se_true = 0.0;
  double se_wrong = 0.0;
  std::vector<double> twist_errors;
  for (int k = 0; k < 6000 && sim.Truth().course_x_m < 5.5; ++k) {
    const model::Configuration cfg = sim.Truth().config;
    const bool central_down = sim.Truth().in_contact[0];
    const WheelRates rates = sim.NoSlipWheelRates(0.3);
    EXPECT_EQ(sim.Step(rates, 0.005), StepStatus::kOk);
    if (!central_down || !sim.Truth().in_contact[0]) continue;  // the model assumes contact
    model::Configuration wrong = cfg;
    for (int j = 1; j <= 2; ++j) {
      wrong.end_pod(j).alpha_rad += error.end_pod(j).alpha_rad;
      wrong.end_pod(j).gamma_rad += error.end_pod(j).gamma_rad;
    }
    wrong.gamma0_rad += error.gamma0_rad;
    const GroundTruth& t = sim.Truth();
    const model::Twist V(t.w_WB_B, t.v_WO_B);
    const SlipResidual r_true = ModelSlipResidual(g, cfg, rates, V);
    const SlipResidual r_wrong = ModelSlipResidual(g, wrong, rates, V);
    if (r_true.singular || r_wrong.singular) continue;
    st.max_true = std::max(st.max_true, r_true.norm);
    se_true += r_true.norm * r_true.norm;
    se_wrong += r_wrong.norm * r_wrong.norm;
    // The model's odometry (its forward velocity) against the plant's sagittal truth.
    const model::ForwardResult f = model::ForwardVelocity(g, cfg, rates);
    const double e = std::max({std::abs(f.V_WB_B.linear().x() - t.v_WO_B.x()),
                               std::abs(f.V_WB_B.linear().z() - t.v_WO_B.z()),
                               std::abs(f.V_WB_B.angular().y() - t.w_WB_B.y())});
    twist_errors.push_back(e);
    ++st.n;
  }
  std::sort(twist_errors.begin(), twist_errors.end());
  st.median_twist_error = twist_errors.empty() ? 0.0 : twist_errors[twist_errors.size() / 2];
  st.p99_twist_error = twist_errors.empty() ? 0.0 : twist_errors[twist_errors.size() * 99 / 100];
  st.rms_true = std::sqrt(se_true / std::max(1, st.n));
  st.rms_wrong = std::sqrt(se_wrong / std::max(1, st.n));
  return st;
}

TEST(sim_Loop, ForwardSlipResidualSmallWithTrueConfigurationLargeWithWrongOne) {
  model::Configuration error;
  error.front.alpha_rad = 8.0 * kDeg;
  error.rear.alpha_rad = -8.0 * kDeg;
  error.front.gamma_rad = 10.0 * kDeg;
  error.rear.gamma_rad = -10.0 * kDeg;
  error.gamma0_rad = 5.0 * kDeg;
  for (const char* course : {"ramp15", "step40"}) {
    const ResidualStats st = ForwardResiduals(course, error);
    std::printf(
        "%s: %d samples, slip residual with true configuration rms %.2e max %.2e, with "
        "wrong configuration rms %.2e; model odometry error median %.2e p99 %.2e\n",
        course, st.n, st.rms_true, st.max_true, st.rms_wrong, st.median_twist_error, st.p99_twist_error);
    EXPECT_GT(st.n, 500);
    // 0.005: a few mm/s, the plant's one-step discretisation at kinks of the paths.
    EXPECT_LT(st.rms_true, 0.005) << course;
    EXPECT_GT(st.rms_wrong, 5.0 * st.rms_true) << course;
    EXPECT_GT(st.rms_wrong, 0.02) << course;
    EXPECT_LT(st.median_twist_error, 1e-3) << course;
  }
}

// The vehicle's control law with the TRUE configuration, against the plant's own no-slip
// rates for the same speed (the largest wheel's difference, as a rim speed): the
// operator's forward laid onto the central pod's ground (model::AlongCentralGround)
// agrees with what the mechanism can do; a body-frame forward velocity on the ramp
// (where the body stays level and the central ground is at -15 deg) does not.
double RampRateMismatchRms(bool along_ground) {
  Simulator sim(Course("ramp15"));
  const model::Geometry& g = sim.Options().geometry;
  const double speed_mps = 0.3;
  double se = 0.0;
  int n = 0;
  for (int k = 0; k < 6000 && sim.Truth().course_x_m < 5.5; ++k) {
    const model::Configuration& cfg = sim.Truth().config;
    const model::Twist V =
        along_ground ? model::AlongCentralGround(cfg, BodyTwist(speed_mps, 0.0)) : BodyTwist(speed_mps, 0.0);
    const model::InverseResult inv = model::InverseVelocity(g, cfg, V, g.wheel_rate_limit_radps);
    const double d =
        (inv.wheel_rates_radps - sim.NoSlipWheelRates(speed_mps)).cwiseAbs().maxCoeff() * g.wheel_radius_m;
    se += d * d;
    ++n;
    EXPECT_EQ(sim.Step(inv.wheel_rates_radps, 0.005), StepStatus::kOk);
  }
  EXPECT_GE(sim.Truth().course_x_m, 5.5);
  return std::sqrt(se / std::max(1, n));
}

TEST(sim_Loop, ForwardAlongTheCentralGroundKeepsTheRatesAdmissibleOnTheRamp) {
  const double along = RampRateMismatchRms(true);
  const double body = RampRateMismatchRms(false);
  std::printf(
      "ramp15, model on the true configuration: rate mismatch RMS %.4f m/s along the "
      "central ground, %.4f m/s body-frame forward\n",
      along, body);
  // Along the central ground only the transitions at the ramp's ends remain; the
  // figures: docs/BENCHMARKS.md "Alternatives measured against the defaults".
  EXPECT_LT(along, 0.008);
  EXPECT_GT(body, 3.0 * along);
}

}  // namespace
}  // namespace rover::sim
