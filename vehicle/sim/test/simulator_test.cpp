#include "rover/sim/simulator.hpp"

#include <gtest/gtest.h>

#include <array>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>
#include "rover/common/units.hpp"

namespace rover::sim {
namespace {

constexpr double kDeg = rover::kDegToRad;

SimOptions Course(const char* name, std::uint32_t seed = 1) {
  SimOptions o;
  UseCalibratedSensors(&o);
  const Result<TerrainCourse> r = BuiltinCourse(name);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  if (r.ok()) o.course = *r;
  o.seed = seed;
  return o;
}

TEST(sim_Simulator, FlatGroundBodySpeedIsWheelRateTimesRadius) {
  Simulator sim(Course("flat"));
  const double w = 1.25;  // rad/s
  const WheelRates cmd = WheelRates::Constant(w);
  const double x0 = sim.Truth().X_WB.translation().x();
  for (int k = 0; k < 400; ++k) ASSERT_EQ(sim.Step(cmd, 0.005), StepStatus::kOk);
  const double R = sim.Options().geometry.wheel_radius_m;
  // Exact up to the solver's tolerance: flat ground needs no slip at equal rates.
  EXPECT_NEAR(sim.Truth().X_WB.translation().x() - x0, w * R * 2.0, 1e-9);
  EXPECT_NEAR(sim.Truth().v_WO_B.x(), w * R, 1e-9);
  EXPECT_NEAR(sim.Truth().pitch_rad, 0.0, 1e-12);
  for (int j = 0; j < 3; ++j) {
    EXPECT_TRUE(sim.Truth().in_contact[static_cast<std::size_t>(j)]);
    EXPECT_NEAR(sim.Truth().slip[static_cast<std::size_t>(j)].longitudinal_mps, 0.0, 1e-9);
  }
  EXPECT_NEAR(sim.Truth().config.front.alpha_rad, 0.0, 1e-12);
  EXPECT_NEAR(sim.Truth().config.front.gamma_rad, 0.0, 1e-12);
}

// Drives with the simulator's own no-slip rates at `speed` until the body origin passes
// course x `x_end`, calling `check` after every 5 ms step.
template <typename F>
void Drive(Simulator& sim, double speed, double x_end, F check) {
  for (int k = 0; k < 20000 && sim.Truth().course_x_m < x_end; ++k) {
    ASSERT_EQ(sim.Step(sim.NoSlipWheelRates(speed), 0.005), StepStatus::kOk);
    check(sim.Truth());
  }
  ASSERT_GE(sim.Truth().course_x_m, x_end) << "rover got stuck";
}

TEST(sim_Simulator, RampPodsTakeTheRampRelativeAngle) {
  // ramp15: flat to x = 2.5, 15 deg up to x = 5.5. While all three axles are on the
  // slope, the end pods sit at the ramp angle: their world pitch theta + alpha_j is the
  // ramp's -15 deg (nose up) and their contact angle is ~0. Tolerance 1 deg: the
  // body's pitch moves a little on the transitions (held by the solver's pitch damping).
  Simulator sim(Course("ramp15"));
  int checked = 0;
  Drive(sim, 0.3, 4.0, [&](const GroundTruth& t) {
    const double x1 = t.course_x_m + 0.55;
    const double x2 = t.course_x_m - 0.55;
    if (x2 > 2.5 + 0.3 && x1 < 5.5 - 0.3) {
      ++checked;
      for (int j = 1; j <= 2; ++j) {
        const auto& a = t.config.end_pod(j);
        EXPECT_NEAR(t.pitch_rad + a.alpha_rad, -15.0 * kDeg, 1.0 * kDeg);
        EXPECT_NEAR(a.gamma_rad, 0.0, 1.0 * kDeg);
      }
      EXPECT_TRUE(t.in_contact[0]);
    }
  });
  EXPECT_GT(checked, 100);
  // Back on flat ground at the top: everything returns to zero.
  Drive(sim, 0.3, 7.5, [](const GroundTruth&) {});
  // 0.5 deg: the body keeps a small pitch offset from the transitions (pitch damping).
  EXPECT_NEAR(sim.Truth().config.front.alpha_rad, 0.0, 0.5 * kDeg);
  EXPECT_NEAR(sim.Truth().config.rear.alpha_rad, 0.0, 0.5 * kDeg);
  EXPECT_NEAR(sim.Truth().X_WB.translation().z(), 3.0 * std::tan(15.0 * kDeg) + 0.12, 0.01);
}

TEST(sim_Simulator, ClimbsTheStepAndTheStairs) {
  for (const char* name : {"step40", "stairs"}) {
    Simulator sim(Course(name));
    bool lifted = false;
    double min_gamma = 0.0;
    Drive(sim, 0.3, 5.5, [&](const GroundTruth& t) {
      lifted = lifted || !t.in_contact[0];
      min_gamma = std::min(min_gamma, t.config.front.gamma_rad);
      // End pods' axles always ride exactly on their wheel-centre paths.
      for (int j = 1; j <= 2; ++j) {
        const Eigen::Vector3d& c = t.p_WC[static_cast<std::size_t>(j)];
        EXPECT_NEAR(c.z(), sim.PathHeightAt(t.course_x_m + (c.x() - t.X_WB.translation().x())), 2e-3);
      }
    });
    const double top = std::string(name) == "step40" ? 0.40 : 0.85;
    EXPECT_NEAR(sim.Truth().p_WC[1].z(), top + 0.24, 1e-6) << name;
    EXPECT_NEAR(sim.Truth().p_WC[2].z(), top + 0.24, 1e-6) << name;
    // A riser turns the front contact almost vertical (MODEL.md: gamma -> -90 deg).
    if (std::string(name) == "step40") {
      EXPECT_LT(min_gamma, -80.0 * kDeg);
    }
    // The oracle's rates let the body settle (hard sink), so it never lifts; plain equal
    // rates do, while the front pod climbs the riser.
    (void)lifted;
  }
}

TEST(sim_Simulator, EqualRatesOnTheStepShowAsSlip) {
  Simulator sim(Course("step40"));
  double max_slip = 0.0;
  for (int k = 0; k < 1400; ++k) {
    sim.Step(WheelRates::Constant(0.3 / 0.24), 0.005);
    for (const PodSlip& s : sim.Truth().slip) max_slip = std::max(max_slip, std::abs(s.longitudinal_mps));
  }
  EXPECT_GT(max_slip, 0.05);  // the geometry cannot follow equal wheel speeds over a riser
}

// step30: eq. 11 lets the front pod and the central pod climb the 0.30 m face, not the
// rear pod behind them (docs/ASSIST.md "Climb margin"). The plant stalls it at the foot: the rover
// stands, every wheel spinning; without the climb limit the kinematic plant climbs it.
TEST(sim_Simulator, APodStallsAtAFaceEq11SaysItCannotClimbAndTheWheelsSpin) {
  const auto drive = [](Simulator& sim, int steps) {
    for (int k = 0; k < steps; ++k)
      ASSERT_EQ(sim.Step(WheelRates::Constant(0.3 / 0.24), 0.005), StepStatus::kOk);
  };
  Simulator sim(Course("step30"));
  drive(sim, 2400);  // 12 s
  const GroundTruth stalled = sim.Truth();
  EXPECT_TRUE(stalled.climb_blocked[model::kRearPod]);
  EXPECT_FALSE(stalled.climb_blocked[model::kFrontPod] || stalled.climb_blocked[model::kCentralPod]);
  EXPECT_NEAR(stalled.p_WC[1].z(), 0.30 + 0.24, 1e-6);  // the front pod is up
  EXPECT_NEAR(stalled.p_WC[2].z(), 0.24, 1e-6);         // the rear pod is not
  drive(sim, 400);
  EXPECT_NEAR(sim.Truth().course_x_m, stalled.course_x_m, 1e-6) << "a stalled rover stands";
  EXPECT_NEAR(sim.Truth().pitch_rad, stalled.pitch_rad, 1e-6);
  for (const PodSlip& slip : sim.Truth().slip) EXPECT_NEAR(slip.longitudinal_mps, -0.3, 1e-3);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(sim.Truth().no_slip_wheel_rates_radps(i), 0.0, 1e-3);
  // Backing away frees it; driving on, it stalls at the foot again.
  for (int k = 0; k < 100; ++k)
    ASSERT_EQ(sim.Step(WheelRates::Constant(-0.3 / 0.24), 0.005), StepStatus::kOk);
  EXPECT_FALSE(sim.Truth().climb_blocked[model::kRearPod]);
  EXPECT_LT(sim.Truth().course_x_m, stalled.course_x_m - 0.1);
  drive(sim, 400);
  EXPECT_TRUE(sim.Truth().climb_blocked[model::kRearPod]);
  EXPECT_NEAR(sim.Truth().course_x_m, stalled.course_x_m, 1e-3);

  SimOptions no_limit = Course("step30");
  no_limit.climb_limit = false;
  Simulator kinematic(no_limit);
  drive(kinematic, 2800);
  EXPECT_NEAR(kinematic.Truth().p_WC[2].z(), 0.30 + 0.24, 1e-6);
  EXPECT_FALSE(kinematic.Truth().climb_blocked[model::kRearPod]);
}

TEST(sim_Simulator, CentralPodUnloadsWhileTheFrontPodClimbs) {
  Simulator sim(Course("step40"));
  bool lifted = false;
  double max_clearance = 0.0;
  for (int k = 0; k < 1400; ++k) {
    sim.Step(WheelRates::Constant(0.3 / 0.24), 0.005);
    lifted = lifted || !sim.Truth().in_contact[0];
    max_clearance = std::max(max_clearance, sim.Truth().central_clearance_m);
    EXPECT_EQ(sim.Truth().slip[0].longitudinal_mps == 0.0 || sim.Truth().in_contact[0], true);
  }
  EXPECT_TRUE(lifted);
  EXPECT_GT(max_clearance, 0.005);
}

TEST(sim_Simulator, NoSlipRatesAreFollowedExactly) {
  for (const char* name : {"step40", "stairs", "side", "rough"}) {
    Simulator sim(Course(name));
    double max_slip = 0.0;
    Drive(sim, 0.3, 5.0, [&](const GroundTruth& t) {
      for (const PodSlip& s : t.slip) max_slip = std::max(max_slip, std::abs(s.longitudinal_mps));
    });
    EXPECT_LT(max_slip, 1e-5) << name;
  }
}

TEST(sim_Simulator, SideCourseMovesTheRollJoints) {
  Simulator sim(Course("side"));
  double max_beta = 0.0;
  double min_beta = 0.0;
  Drive(sim, 0.3, 8.0, [&](const GroundTruth& t) {
    for (int j = 1; j <= 2; ++j) {
      max_beta = std::max(max_beta, t.config.end_pod(j).beta_rad);
      min_beta = std::min(min_beta, t.config.end_pod(j).beta_rad);
    }
  });
  // A 0.12 m plank under the left wheels of a 0.60 m track: asin(0.12 / 0.6) = 11.5 deg
  // at the pod while the body is still level; the body rolls too once it is on it.
  EXPECT_GT(max_beta, 8.0 * kDeg);
  EXPECT_LT(min_beta, -6.0 * kDeg);
}

TEST(sim_Simulator, DeterministicForASeed) {
  auto run = [](std::uint32_t seed) {
    SimOptions o = Course("rough", seed);
    Simulator sim(o);
    std::vector<double> out;
    for (int k = 0; k < 600; ++k) {
      sim.Step(WheelRates::Constant(1.2), 0.005);
      const hw::SensorFrame& f = sim.LatestSensors();
      out.push_back(f.body_imu.gyro_radps.y());
      out.push_back(f.front_imu.accel_mps2.x());
      out.push_back(f.wheels.rate_radps[2]);
      out.push_back(sim.Truth().config.front.alpha_rad);
    }
    return out;
  };
  const auto a = run(5);
  const auto b = run(5);
  const auto c = run(6);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(sim_Simulator, SensorsMatchTruthWithoutNoise) {
  SimOptions o = Course("stairs");
  o.sensor_noise = false;
  o.imu.motion_acceleration = false;  // the gravity-only accelerometer
  Simulator sim(o);
  Drive(sim, 0.3, 3.0, [&](const GroundTruth& t) {
    const hw::SensorFrame& f = sim.LatestSensors();
    // Gravity in each IMU frame: accel = R_WS^T * (0, 0, g).
    const Eigen::Vector3d g{0.0, 0.0, 9.8};
    EXPECT_LT((f.front_imu.accel_mps2 - t.R_WP[1].transpose() * g).norm(), 1e-9);
    EXPECT_LT((f.body_imu.gyro_radps - t.w_WB_B).norm(), 1e-9);
    EXPECT_NEAR(f.front_joints.alpha_rad, t.config.front.alpha_rad, 1e-12);
  });
}

// With motion acceleration (the default) each accelerometer measures R^T (a + g) with
// a the second difference of its point's position over the frames (O for the body,
// the axle midpoint for a pod), and the bias drifts as a random walk.
TEST(sim_Simulator, AccelerometersMeasureTheMotionAccelerationOfTheirPoint) {
  SimOptions o = Course("step40");
  o.sensor_noise = false;
  Simulator sim(o);
  const Eigen::Vector3d g{0.0, 0.0, 9.8};
  const double dt = 0.005;
  std::array<Eigen::Vector3d, 3> p1{sim.Truth().X_WB.translation(), sim.Truth().p_WC[1], sim.Truth().p_WC[2]};
  std::array<Eigen::Vector3d, 3> p0 = p1;
  double max_a = 0.0;
  for (int k = 0; k < 1200; ++k) {
    ASSERT_EQ(sim.Step(model::WheelRates::Constant(0.3 / 0.24), dt), StepStatus::kOk);
    const GroundTruth& t = sim.Truth();
    const std::array<Eigen::Vector3d, 3> p2{t.X_WB.translation(), t.p_WC[1], t.p_WC[2]};
    const hw::SensorFrame& f = sim.LatestSensors();
    const hw::ImuSample* imu[3] = {&f.body_imu, &f.front_imu, &f.rear_imu};
    for (std::size_t i = 0; i < 3; ++i) {
      const Eigen::Vector3d a = k == 0 ? Eigen::Vector3d((p2[i] - p1[i]) / (dt * dt))
                                       : Eigen::Vector3d((p2[i] - 2.0 * p1[i] + p0[i]) / (dt * dt));
      EXPECT_LT((t.a_W[i] - a).norm(), 1e-6 * std::max(1.0, a.norm())) << k << " " << i;
      EXPECT_LT((imu[i]->accel_mps2 - t.R_WP[i].transpose() * (a + g)).norm(),
                1e-6 * std::max(1.0, a.norm()));
      max_a = std::max(max_a, a.norm());
    }
    p0 = p1;
    p1 = p2;
  }
  EXPECT_GT(max_a, 1.0);  // the riser contact decelerates the rover: not quasi-static
}

TEST(sim_Simulator, AccelerometerBiasDrifts) {
  SimOptions o = Course("flat");
  o.imu.accel_noise_density_mps2_rthz = 0.0;
  o.imu.gyro_noise_density_radps_rthz = 0.0;
  Simulator sim(o);
  const Eigen::Vector3d a0 = sim.LatestSensors().body_imu.accel_mps2;
  for (int k = 0; k < 12000; ++k) ASSERT_EQ(sim.Step(model::WheelRates::Zero(), 0.005), StepStatus::kOk);
  // At rest: only the bias moves; after 60 s its random walk is ~0.26e-3 * sqrt(60) = 2 mm/s^2
  // per axis. Non-zero and bounded.
  const double drift = (sim.LatestSensors().body_imu.accel_mps2 - a0).norm();
  EXPECT_GT(drift, 1e-4);
  EXPECT_LT(drift, 0.02);
}

TEST(sim_Simulator, DropoutsInvalidateTheRequestedSensor) {
  SimOptions o = Course("flat");
  o.dropouts.push_back({SensorId::kFrontImu, 0.5, 1.5});
  o.joint_encoders_enabled = false;
  Simulator sim(o);
  for (int k = 1; k <= 400; ++k) {
    sim.Step(WheelRates::Constant(1.0), 0.005);
    const double t = sim.Truth().time_s;
    const bool in_window = t >= 0.5 && t < 1.5;
    ASSERT_EQ(sim.LatestSensors().front_imu.valid, !in_window) << t;
    ASSERT_TRUE(sim.LatestSensors().rear_imu.valid);
    ASSERT_FALSE(sim.LatestSensors().front_joints.valid);
  }
}

TEST(sim_Simulator, BadStepInputIsRejectedNotFatal) {
  Simulator sim(Course("flat"));
  EXPECT_EQ(sim.Step(WheelRates::Constant(1.0), 0.0), StepStatus::kInvalidInput);
  EXPECT_EQ(sim.Step(WheelRates::Constant(1.0), std::nan("")), StepStatus::kInvalidInput);
  WheelRates bad = WheelRates::Constant(1.0);
  bad(3) = std::nan("");
  EXPECT_EQ(sim.Step(bad, 0.005), StepStatus::kOk);
  EXPECT_TRUE(sim.Truth().X_WB.matrix().allFinite());
  // Rates beyond the motor limit are clamped.
  EXPECT_EQ(sim.Step(WheelRates::Constant(1e9), 0.005), StepStatus::kOk);
  EXPECT_EQ(sim.LatestSensors().wheels.rate_radps[0] > 0.0, true);
  EXPECT_LT(sim.LatestSensors().wheels.rate_radps[0], 8.1);
}

TEST(sim_Simulator, TurningOnFlatGroundIntegratesHeading) {
  SimOptions o = Course("flat");
  Simulator sim(o);
  for (int k = 0; k < 200; ++k) sim.Step(sim.NoSlipWheelRates(0.2, 0.5), 0.005);
  EXPECT_NEAR(sim.Truth().yaw_rad, 0.5, 1e-9);
  EXPECT_NEAR(sim.Truth().w_WB_B.z(), 0.5, 1e-6);
}

// GroundTruth::no_slip_wheel_rates_radps: for a straight drive it is the command plus
// each pod's longitudinal slip over R (the closed-loop tests' "no-slip rates of the
// motion that happened"); driving the plant's own no-slip rates, it is those rates;
// turning, the left/right difference is the body's yaw rate.
TEST(sim_Simulator, NoSlipWheelRatesOfTheMotionThatHappened) {
  const int pod_of_wheel[6] = {1, 1, 0, 0, 2, 2};
  Simulator sim(Course("step40"));
  const double R = sim.Options().geometry.wheel_radius_m;
  double max_diff = 0.0;
  double max_slip_term = 0.0;
  bool lifted_seen = false;
  for (int k = 0; k < 1400; ++k) {
    const WheelRates cmd = WheelRates::Constant(0.3 / 0.24);
    ASSERT_EQ(sim.Step(cmd, 0.005), StepStatus::kOk);
    const GroundTruth& t = sim.Truth();
    lifted_seen = lifted_seen || !t.in_contact[0];
    for (int i = 0; i < 6; ++i) {
      const double slip = t.slip[static_cast<std::size_t>(pod_of_wheel[i])].longitudinal_mps;
      max_diff = std::max(max_diff, std::abs(t.no_slip_wheel_rates_radps(i) - (cmd(i) + slip / R)));
      max_slip_term = std::max(max_slip_term, std::abs(slip / R));
    }
  }
  EXPECT_TRUE(lifted_seen);       // the lifted central pod's case was covered
  EXPECT_GT(max_slip_term, 0.2);  // the riser makes the equal rates slip: a real check
  EXPECT_LT(max_diff, 1e-9);

  Simulator exact(Course("stairs"));
  double max_oracle_diff = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const WheelRates cmd = exact.NoSlipWheelRates(0.3);
    ASSERT_EQ(exact.Step(cmd, 0.005), StepStatus::kOk);
    max_oracle_diff =
        std::max(max_oracle_diff, (exact.Truth().no_slip_wheel_rates_radps - cmd).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(max_oracle_diff, 1e-4);

  Simulator turning(Course("flat"));
  WheelRates cmd = WheelRates::Constant(1.0);
  for (int i : {0, 2, 4}) cmd(i) = 1.5;  // right wheels faster: a left turn
  for (int k = 0; k < 100; ++k) ASSERT_EQ(turning.Step(cmd, 0.005), StepStatus::kOk);
  const GroundTruth& t = turning.Truth();
  const double d = turning.Options().geometry.half_track_m;
  for (int i : {0, 2, 4}) {
    EXPECT_NEAR(t.no_slip_wheel_rates_radps(i) - t.no_slip_wheel_rates_radps(i + 1),
                2.0 * t.w_WB_B.z() * d / R, 1e-6);
    EXPECT_NEAR(t.no_slip_wheel_rates_radps(i), 1.5, 1e-6);  // flat, straight-track rolling
  }
}

}  // namespace
}  // namespace rover::sim
