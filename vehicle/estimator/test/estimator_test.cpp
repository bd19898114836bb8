// Estimator against simulator truth (seeded runs at 0.3 m/s).
#include "rover/estimator/estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "rover/sim/simulator.hpp"
#include "rover/common/units.hpp"

namespace rover::estimator {
namespace {

constexpr double kDeg = rover::kDegToRad;

struct Errors {
  double rms_alpha_deg = 0.0;
  double rms_beta_deg = 0.0;
  double rms_gamma_deg = 0.0;
  double max_alpha_deg = 0.0;
  int samples = 0;
  int gamma_samples = 0;
  int gamma_excluded = 0;
};

// The estimator's sensor model for Course()'s gravity-only IMU (see there).
EstimatorOptions LegacyImuEstimatorOptions() {
  EstimatorOptions o;
  o.tilt_motion_model = false;
  o.gyro_noise_density_radps_rthz = 3.0e-4;
  o.accel_noise_density_mps2_rthz = 1.5e-3;
  return o;
}

// The sensors these accuracy targets were set for: calibrated IMUs sampled together.
sim::SimOptions CalibratedSensors() {
  sim::SimOptions o;
  sim::UseCalibratedSensors(&o);
  return o;
}

struct Scenario {
  sim::SimOptions sim = CalibratedSensors();
  EstimatorOptions est = LegacyImuEstimatorOptions();
  double speed_mps = 0.3;
  double x_end_m = 5.5;
  /// Per-step hook: truth, estimate, frame index; may edit the frame before the update.
  std::function<void(const sim::GroundTruth&, hw::SensorFrame&, int)> edit_frame;
  std::function<void(const sim::GroundTruth&, const EstimatorOutput&, int)> check;
  double t_from_s = 0.0;  ///< errors accumulate from here
  double t_to_s = 1e9;
};

double Sq(double x) { return x * x; }

sim::SimOptions Course(const char* name, std::uint32_t seed) {
  sim::SimOptions o;
  sim::UseCalibratedSensors(&o);
  o.course = sim::BuiltinCourse(name).value();
  o.seed = seed;
  o.joint_encoders_enabled = false;
  // The accuracy targets here are for a gravity-only IMU model: gravity-only
  // accelerometers, constant biases, these densities. The simulator's default is a
  // BMI088 with the motion acceleration of each IMU's point and drifting biases; the
  // estimator on it is measured in closed loop (estimator_closed_loop_test.cpp) and
  // open loop in docs/BENCHMARKS.md.
  o.imu.motion_acceleration = false;
  o.imu.gyro_noise_density_radps_rthz = 3.0e-4;
  o.imu.accel_noise_density_mps2_rthz = 1.5e-3;
  o.imu.gyro_bias_walk_radps_rts = 0.0;
  o.imu.accel_bias_walk_mps2_rts = 0.0;
  return o;
}

// Drives the simulator with its no-slip rates, feeds the estimator, accumulates errors.
// gamma is scored while the pod is in contact, except within 0.1 s after its true value
// jumped by more than 20 deg in one step: a wheel meeting a riser has two contacts at
// once and gamma is set-valued there (the observer sees the jump one sample later).
Errors Drive(const Scenario& run) {
  sim::Simulator sim(run.sim);
  Estimator est(run.est);
  Errors e;
  double se_a = 0.0;
  double se_b = 0.0;
  double se_g = 0.0;
  std::array<double, 3> last_gamma{};
  std::array<double, 3> jump_time{-1.0, -1.0, -1.0};
  hw::SensorFrame frame = sim.LatestSensors();
  est.Update(frame);
  for (int k = 0; k < 40000 && sim.Truth().course_x_m < run.x_end_m; ++k) {
    const sim::GroundTruth& t0 = sim.Truth();
    for (int j = 0; j < 3; ++j) {
      last_gamma[static_cast<std::size_t>(j)] =
          j == 0 ? t0.config.gamma0_rad : t0.config.end_pod(j).gamma_rad;
    }
    EXPECT_EQ(sim.Step(sim.NoSlipWheelRates(run.speed_mps), 0.005), sim::StepStatus::kOk);
    const sim::GroundTruth& t = sim.Truth();
    frame = sim.LatestSensors();
    if (run.edit_frame) run.edit_frame(t, frame, k);
    const EstimatorOutput& out = est.Update(frame);
    if (run.check) run.check(t, out, k);
    for (int j = 0; j < 3; ++j) {
      const double g = j == 0 ? t.config.gamma0_rad : t.config.end_pod(j).gamma_rad;
      if (std::abs(g - last_gamma[static_cast<std::size_t>(j)]) > 20.0 * kDeg) {
        jump_time[static_cast<std::size_t>(j)] = t.time_s;
      }
    }
    if (t.time_s < run.t_from_s || t.time_s > run.t_to_s) continue;
    for (int j = 1; j <= 2; ++j) {
      const double ea = (out.pod(j).alpha_rad - t.config.end_pod(j).alpha_rad) / kDeg;
      const double eb = (out.pod(j).beta_rad - t.config.end_pod(j).beta_rad) / kDeg;
      se_a += ea * ea;
      se_b += eb * eb;
      e.max_alpha_deg = std::max({e.max_alpha_deg, std::abs(ea), std::abs(eb)});
      ++e.samples;
    }
    for (int j = 0; j < 3; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      if (!t.in_contact[jj]) continue;
      if (jump_time[jj] >= 0.0 && t.time_s - jump_time[jj] < 0.1) {
        ++e.gamma_excluded;
        continue;
      }
      const double g_true = j == 0 ? t.config.gamma0_rad : t.config.end_pod(j).gamma_rad;
      const double g_est = j == 0 ? out.gamma0_rad : out.pod(j).gamma_rad;
      se_g += Sq(std::remainder(g_est - g_true, 2.0 * rover::kPi) / kDeg);
      ++e.gamma_samples;
    }
  }
  EXPECT_GE(sim.Truth().course_x_m, run.x_end_m) << "rover did not finish the course";
  e.rms_alpha_deg = std::sqrt(se_a / std::max(1, e.samples));
  e.rms_beta_deg = std::sqrt(se_b / std::max(1, e.samples));
  e.rms_gamma_deg = std::sqrt(se_g / std::max(1, e.gamma_samples));
  return e;
}

std::string Describe(const Errors& e) {
  return "rms alpha " + std::to_string(e.rms_alpha_deg) + " beta " + std::to_string(e.rms_beta_deg) +
         " gamma " + std::to_string(e.rms_gamma_deg) + " deg, max " + std::to_string(e.max_alpha_deg) +
         ", gamma samples " + std::to_string(e.gamma_samples) + " (excluded " +
         std::to_string(e.gamma_excluded) + ")";
}

TEST(estimator_Estimator, StepAndStairsWithoutJointEncoders) {
  for (const char* course : {"step40", "stairs"}) {
    for (std::uint32_t seed : {1u, 2u, 3u}) {
      Scenario run;
      run.sim = Course(course, seed);
      const Errors e = Drive(run);
      SCOPED_TRACE(std::string(course) + " seed " + std::to_string(seed) + ": " + Describe(e));
      std::printf("%s seed %u: %s\n", course, seed, Describe(e).c_str());
      EXPECT_LE(e.rms_alpha_deg, 0.5);
      EXPECT_LE(e.rms_beta_deg, 0.5);
      EXPECT_LE(e.rms_gamma_deg, 2.0);
    }
  }
}

double Err(const sim::GroundTruth& t, const EstimatorOutput& out, int j) {
  return std::max(std::abs(out.pod(j).alpha_rad - t.config.end_pod(j).alpha_rad),
                  std::abs(out.pod(j).beta_rad - t.config.end_pod(j).beta_rad)) /
         kDeg;
}

TEST(estimator_Estimator, TenDegreeInitialErrorConvergesWithinOneSecond) {
  for (const char* course : {"step40", "side"}) {
    Scenario run;
    run.sim = Course(course, 4);
    run.x_end_m = 1.5;  // 1.6 s at 0.3 m/s
    model::Configuration wrong;
    wrong.front.alpha_rad = 10.0 * kDeg;
    wrong.front.beta_rad = -10.0 * kDeg;
    wrong.rear.alpha_rad = -10.0 * kDeg;
    wrong.rear.beta_rad = 10.0 * kDeg;
    run.est.initial_guess = wrong;
    double err_at_1s = 1e9;
    double first_err = 0.0;
    run.check = [&](const sim::GroundTruth& t, const EstimatorOutput& out, int k) {
      if (k == 0) first_err = std::max(Err(t, out, 1), Err(t, out, 2));
      if (t.time_s >= 1.0 && t.time_s < 1.0 + 1e-6 + 0.005) {
        err_at_1s = std::max(Err(t, out, 1), Err(t, out, 2));
      }
      if (t.time_s >= 1.0) {
        EXPECT_LT(Err(t, out, 1), 1.0) << course << " t=" << t.time_s;
        EXPECT_LT(Err(t, out, 2), 1.0) << course << " t=" << t.time_s;
      }
    };
    Drive(run);
    EXPECT_LT(err_at_1s, 1.0) << course;
    std::printf("%s: error after the first update %.3f deg, at 1 s %.3f deg\n", course, first_err, err_at_1s);
  }
}

TEST(estimator_Estimator, TenDegreeErrorWithOverconfidentCovarianceStillRecovers) {
  // A wrong start *and* a tiny initial sigma: the gates reject the (correct) tilt data at
  // first; the run of rejections re-opens the covariance and the filter recovers.
  Scenario run;
  run.sim = Course("step40", 4);
  run.x_end_m = 2.0;
  model::Configuration wrong;
  wrong.front.alpha_rad = 10.0 * kDeg;
  run.est.initial_guess = wrong;
  run.est.initial_sigma_rad = 0.1 * kDeg;
  long gated = 0;
  run.check = [&](const sim::GroundTruth& t, const EstimatorOutput& out, int) {
    gated = out.gated_updates;
    if (t.time_s >= 1.0) {
      EXPECT_LT(Err(t, out, 1), 1.0) << t.time_s;
    }
  };
  Drive(run);
  EXPECT_GT(gated, 0);
}

TEST(estimator_Estimator, PodImuDropoutOfOneSecond) {
  // Rear IMU silent from 2.3 s to 3.3 s while the front pod climbs the 0.40 m riser (the
  // body pitches, so alpha2 moves), and on the stairs a front IMU dropout on the flat
  // approach and over a tread. Error <= 2 deg throughout, covariance grows, RMS <= 0.5 deg
  // afterwards. (A dropout while that very pod tilts over an edge: next test.)
  struct Case {
    const char* course;
    sim::SensorId sensor;
    int pod;
    double t0, t1;
  };
  for (const Case& c : {Case{"step40", sim::SensorId::kRearImu, 2, 2.3, 3.3},
                        Case{"step40", sim::SensorId::kFrontImu, 1, 0.5, 1.5},
                        Case{"stairs", sim::SensorId::kFrontImu, 1, 1.0, 2.0},
                        Case{"stairs", sim::SensorId::kRearImu, 2, 2.6, 3.6}}) {
    Scenario run;
    run.sim = Course(c.course, 6);
    run.sim.dropouts.push_back({c.sensor, c.t0, c.t1});
    double max_err = 0.0;
    double var_before = 0.0;
    double var_end = 0.0;
    double se_after = 0.0;
    int n_after = 0;
    run.check = [&](const sim::GroundTruth& t, const EstimatorOutput& out, int) {
      const double e = Err(t, out, c.pod);
      max_err = std::max(max_err, e);
      const double var = out.pod(c.pod).covariance[0];
      if (t.time_s < c.t0) var_before = var;
      if (t.time_s < c.t1) var_end = var;
      if (t.time_s >= c.t1) {
        se_after += Sq(out.pod(c.pod).alpha_rad - t.config.end_pod(c.pod).alpha_rad) +
                    Sq(out.pod(c.pod).beta_rad - t.config.end_pod(c.pod).beta_rad);
        n_after += 2;
      }
      if (t.time_s >= c.t0 && t.time_s < c.t1) {
        EXPECT_FALSE(out.pod(c.pod).imu_valid);
      }
    };
    Drive(run);
    const double rms_after = std::sqrt(se_after / std::max(1, n_after)) / kDeg;
    std::printf(
        "%s dropout pod %d [%.1f, %.1f): max error %.3f deg, sigma %.3f -> %.3f deg, rms after %.3f deg\n",
        c.course, c.pod, c.t0, c.t1, max_err, std::sqrt(var_before) / kDeg, std::sqrt(var_end) / kDeg,
        rms_after);
    EXPECT_LE(max_err, 2.0) << c.course;
    EXPECT_GT(var_end, 4.0 * var_before) << c.course;
    EXPECT_LE(rms_after, 0.5) << c.course;
  }
}

TEST(estimator_Estimator, PodImuDropoutWhileThatPodClimbsIsALimitation) {
  // Without its IMU (and without joint encoders) nothing observes a pod that tilts over
  // a stair edge: the error grows (docs/BENCHMARKS.md "Estimator open loop"), the
  // covariance says so, and the first samples after the IMU returns pull the estimate
  // back.
  Scenario run;
  run.sim = Course("stairs", 6);
  run.sim.dropouts.push_back({sim::SensorId::kRearImu, 4.0, 5.0});
  double max_err = 0.0;
  double sigma_end = 0.0;
  run.check = [&](const sim::GroundTruth& t, const EstimatorOutput& out, int) {
    if (t.time_s < 5.0) {
      max_err = std::max(max_err, Err(t, out, 2));
      sigma_end = std::sqrt(out.rear.covariance[0]) / kDeg;
    }
    if (t.time_s > 5.05) {
      EXPECT_LT(Err(t, out, 2), 1.0) << t.time_s;
    }
  };
  Drive(run);
  std::printf("climbing dropout: max error %.2f deg, sigma at the end %.2f deg\n", max_err, sigma_end);
  EXPECT_GT(sigma_end, max_err / 3.0);  // the covariance covers the error (3 sigma)
}

TEST(estimator_Estimator, GatesAccelerometerOutliers) {
  Scenario run;
  run.sim = Course("stairs", 7);
  run.edit_frame = [](const sim::GroundTruth&, hw::SensorFrame& f, int k) {
    if (k % 37 == 5) f.front_imu.accel_mps2.x() += 3.0;  // ~17 deg tilt spike
    if (k % 53 == 7) f.rear_joints = {};                 // (no encoders anyway)
  };
  long gated = 0;
  run.check = [&](const sim::GroundTruth&, const EstimatorOutput& out, int) { gated = out.gated_updates; };
  const Errors e = Drive(run);
  std::printf("outliers: %s, gated %ld\n", Describe(e).c_str(), gated);
  EXPECT_GT(gated, 50);
  EXPECT_LE(e.rms_alpha_deg, 0.5);
  EXPECT_LE(e.max_alpha_deg, 1.0);
}

TEST(estimator_Estimator, JointEncodersImproveTheEstimate) {
  Scenario run;
  run.sim = Course("step40", 8);
  run.sim.joint_encoders_enabled = true;
  const Errors with = Drive(run);
  run.est.use_joint_encoders = false;
  const Errors without = Drive(run);
  std::printf("encoders: with %s\n          without %s\n", Describe(with).c_str(), Describe(without).c_str());
  EXPECT_LE(with.rms_alpha_deg, 0.15);
  EXPECT_LE(with.rms_beta_deg, 0.15);
  EXPECT_LT(with.rms_alpha_deg, without.rms_alpha_deg);
}

TEST(estimator_Estimator, SideCourseRollJoints) {
  Scenario run;
  run.sim = Course("side", 9);
  run.x_end_m = 8.0;
  const Errors e = Drive(run);
  std::printf("side: %s\n", Describe(e).c_str());
  EXPECT_LE(e.rms_alpha_deg, 0.5);
  EXPECT_LE(e.rms_beta_deg, 0.5);
}

TEST(estimator_Estimator, BodyImuDropoutAndGarbageDoNotDiverge) {
  Scenario run;
  run.sim = Course("step40", 10);
  run.sim.dropouts.push_back({sim::SensorId::kBodyImu, 1.0, 1.5});
  run.sim.dropouts.push_back({sim::SensorId::kWheelEncoders, 2.0, 2.5});
  run.edit_frame = [](const sim::GroundTruth&, hw::SensorFrame& f, int k) {
    if (k == 300) f.front_imu.gyro_radps.x() = std::nan("");
    if (k == 301) f.rear_imu.accel_mps2.setConstant(1e300);
    if (k == 302) f.dt_s = -1.0;
    if (k == 303) f.wheels.rate_radps[0] = std::numeric_limits<double>::infinity();
  };
  run.check = [&](const sim::GroundTruth& t, const EstimatorOutput& out, int) {
    for (int j = 1; j <= 2; ++j) {
      ASSERT_TRUE(std::isfinite(out.pod(j).alpha_rad));
      ASSERT_TRUE(std::isfinite(out.pod(j).gamma_rad));
      for (double c : out.pod(j).covariance) ASSERT_TRUE(std::isfinite(c));
      if (t.time_s > 2.0) {
        EXPECT_LT(Err(t, out, j), 2.0) << t.time_s;
      }
    }
  };
  Drive(run);
}

TEST(estimator_Estimator, InitialisesFromTheFirstFrame) {
  sim::SimOptions o = Course("ramp15", 11);
  o.start_x_m = 4.0;  // start on the slope
  sim::Simulator sim(o);
  Estimator est;
  const EstimatorOutput& out = est.Update(sim.LatestSensors());
  ASSERT_TRUE(out.initialized);
  EXPECT_NEAR(out.front.alpha_rad, sim.Truth().config.front.alpha_rad, 0.5 * kDeg);
  EXPECT_NEAR(out.rear.alpha_rad, sim.Truth().config.rear.alpha_rad, 0.5 * kDeg);
}

}  // namespace
}  // namespace rover::estimator

namespace rover::estimator {
namespace {

// The terrain-trace anchor (docs/ESTIMATOR.md "The terrain trace"), open loop on the
// default IMU (motion acceleration, drifting biases) and the default options: while the
// central pod climbs the step it holds the rear pod, which is on the flat bottom that
// the pods ahead traced; and it holds a pod only where that pod's true path runs along
// the traced ground (never on the riser or its edge: the registration is right).
TEST(estimator_Estimator, TerrainTraceHoldsTheRearPodOnlyOnTracedGround) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    Scenario run;
    run.sim.course = sim::BuiltinCourse("step40").value();
    run.sim.seed = seed;
    run.sim.joint_encoders_enabled = false;
    run.est = EstimatorOptions{};
    run.est.use_joint_encoders = false;
    int climbing = 0;
    int climbing_held = 0;
    int held = 0;
    double worst_held_path_deg = 0.0;
    Eigen::Vector3d p_rear_prev = Eigen::Vector3d::Zero();
    run.check = [&](const sim::GroundTruth& t, const EstimatorOutput& out, int k) {
      const Eigen::Vector3d d = t.p_WC[2] - p_rear_prev;
      p_rear_prev = t.p_WC[2];
      if (k == 0 || d.norm() < 1e-4) return;  // the true path direction needs motion
      const double path_deg = std::atan2(d.z(), d.head<2>().norm()) / kDeg;
      if (std::abs(t.config.gamma0_rad) > 20.0 * kDeg) {
        ++climbing;
        if (out.trace_anchored[2]) ++climbing_held;
      }
      if (out.trace_anchored[2]) {
        ++held;
        worst_held_path_deg = std::max(worst_held_path_deg, std::abs(path_deg));
      }
    };
    const Errors e = Drive(run);
    std::printf(
        "step40 seed %u: %s; central climbing %d samples, rear held %d of them; rear held %d "
        "samples, worst true path there %.2f deg\n",
        seed, Describe(e).c_str(), climbing, climbing_held, held, worst_held_path_deg);
    EXPECT_GT(climbing, 100);
    EXPECT_GT(climbing_held, climbing / 2);
    EXPECT_GT(held, 500);
    EXPECT_LT(worst_held_path_deg, 2.0);
    EXPECT_LE(e.rms_gamma_deg, 2.0);
  }
}

// The estimator made to believe the rover turns: from `from_s` on, a yaw rate about the
// world's up (seen in each IMU's pod) added to every gyro, while the simulator drives
// straight. Joint encoders off, the estimator's defaults.
Scenario BelievedTurnScenario(const char* course, double yaw_rate_radps, double from_s) {
  Scenario run;
  run.sim.course = sim::BuiltinCourse(course).value();
  run.sim.seed = 1;
  run.sim.joint_encoders_enabled = false;
  run.est = EstimatorOptions{};
  run.est.use_joint_encoders = false;
  run.edit_frame = [yaw_rate_radps, from_s](const sim::GroundTruth& t, hw::SensorFrame& f, int) {
    if (t.time_s < from_s) return;
    const Eigen::Vector3d w_W{0.0, 0.0, yaw_rate_radps};
    f.body_imu.gyro_radps += t.R_WP[0].transpose() * w_W;
    f.front_imu.gyro_radps += t.R_WP[1].transpose() * w_W;
    f.rear_imu.gyro_radps += t.R_WP[2].transpose() * w_W;
  };
  return run;
}

// The trace counts the ground an axle passes over, wherever the heading points: on a
// steady turn the rear axle follows the front axle's circle and the central axle runs
// L^2 / (2 R) inside it. A yaw rate added to every gyro from 3 s on makes the estimator
// believe it turns (BelievedTurnScenario; flat ground, so nothing else changes): at 0.1 rad/s (R = 3 m, the
// central axle 5 cm inside) both following pods keep the trace; at 0.5 rad/s (R = 0.6 m,
// 21 cm inside) neither does.
TEST(estimator_Estimator, TerrainTraceFollowsAGentleTurnNotATightOne) {
  for (double yaw_rate_radps : {0.1, 0.5}) {
    Scenario run = BelievedTurnScenario("flat", yaw_rate_radps, 3.0);
    run.x_end_m = 5.5;
    int held_straight = 0;
    std::array<int, 3> held_turning{};
    run.check = [&](const sim::GroundTruth& t, const EstimatorOutput& out, int) {
      if (t.time_s > 2.0 && t.time_s < 3.0 && (out.trace_anchored[0] || out.trace_anchored[2]))
        ++held_straight;
      // From when the pods meet ground traced during the turn (1.1 m, 3.7 s, after it began).
      for (std::size_t j : {std::size_t{0}, std::size_t{2}}) {
        if (t.time_s > 7.0 && out.trace_anchored[j]) ++held_turning[j];
      }
    };
    Drive(run);
    std::printf("yaw rate %.1f rad/s: held straight %d, turning central %d rear %d\n", yaw_rate_radps,
                held_straight, held_turning[0], held_turning[2]);
    EXPECT_GT(held_straight, 150);
    if (yaw_rate_radps < 0.2) {
      EXPECT_GT(held_turning[0], 500);
      EXPECT_GT(held_turning[2], 500);
    } else {
      EXPECT_EQ(held_turning[0], 0);
      EXPECT_EQ(held_turning[2], 0);
    }
  }
}

// On a cross slope a turn changes the direction a pod meets on the traced ground (the
// slope along its heading): with the same gentle turn (0.1 rad/s from 2 s on, the
// rear pod 0.37 rad from the front pod's heading there) the rear pod uses no bin where
// it rolls by 11.5 deg on the side course's plank, and still uses those on the level
// ground after it; driving straight it uses both.
TEST(estimator_Estimator, TerrainTraceTurningLeavesOutACrossSlope) {
  for (double yaw_rate_radps : {0.0, 0.1}) {
    // From 2 s on: after the start-up calibration, which would take it for an offset.
    Scenario run = BelievedTurnScenario("side", yaw_rate_radps, 2.0);
    int held_rolled = 0;
    int held_level = 0;
    run.check = [&](const sim::GroundTruth& t, const EstimatorOutput& out, int) {
      if (t.time_s < 6.0 || !out.trace_anchored[2]) return;
      const double rear_roll_rad = std::atan2(t.R_WP[2](2, 1), t.R_WP[2](2, 2));
      if (std::abs(rear_roll_rad) > 10.0 * kDeg) ++held_rolled;
      if (std::abs(rear_roll_rad) < 0.5 * kDeg) ++held_level;
    };
    Drive(run);
    std::printf("yaw rate %.1f rad/s: rear held rolled %d, level %d\n", yaw_rate_radps, held_rolled,
                held_level);
    EXPECT_GT(held_level, 50);
    if (yaw_rate_radps > 0.0) {
      EXPECT_EQ(held_rolled, 0);
    } else {
      EXPECT_GT(held_rolled, 200);
    }
  }
}

}  // namespace
}  // namespace rover::estimator

namespace rover::estimator {
namespace {

// One frame without a valid body IMU leaves a gap in the trace's along-track coordinate:
// the trace is forgotten (no anchor until the pods ahead have traced the ground under
// the following axles again, ~0.55 m later), not used misregistered.
TEST(estimator_Estimator, TerrainTraceForgottenAfterAFrameGap) {
  Scenario run;
  run.sim.course = sim::BuiltinCourse("flat").value();
  run.sim.seed = 2;
  run.sim.joint_encoders_enabled = false;
  run.est = EstimatorOptions{};
  run.est.use_joint_encoders = false;
  run.x_end_m = 3.5;
  double gap_s = -1.0;
  int held_before = 0;
  int held_soon_after = 0;
  int held_later = 0;
  run.edit_frame = [&](const sim::GroundTruth& t, hw::SensorFrame& f, int) {
    if (gap_s < 0.0 && t.time_s >= 3.0) {
      gap_s = t.time_s;
      f.body_imu.valid = false;
    }
  };
  run.check = [&](const sim::GroundTruth& t, const EstimatorOutput& out, int) {
    const bool h = out.trace_anchored[0] || out.trace_anchored[2];
    if (!h) return;
    if (gap_s < 0.0) {
      ++held_before;
    } else if (t.time_s < gap_s + 1.0) {
      ++held_soon_after;
    } else {
      ++held_later;
    }
  };
  Drive(run);
  EXPECT_GT(held_before, 100);
  EXPECT_EQ(held_soon_after, 0);
  EXPECT_GT(held_later, 100);
}

TEST(estimator_EstimatorDeathTest, EndPodAccessorsTakeOnlyTheFrontOrRearPod) {
  EstimatorOutput out;
  hw::SensorFrame frame;
  EXPECT_EQ(&out.pod(model::kRearPod), &out.rear);
  EXPECT_DEATH((void)out.pod(model::kCentralPod), "EstimatorOutput::pod");
  EXPECT_DEATH((void)frame.pod_imu(3), "end pod j must be 1");
  EXPECT_DEATH((void)frame.pod_joints(0), "end pod j must be 1");
}

// One body-accelerometer sample far off (a glitch within a BMI088's 24 g) carries a
// velocity change of 0.3-0.6 m/s that did not happen. Every pod then slips against the
// inertial prediction, or the wheels pull the velocity toward the vertical, where no
// anchor turns it back (docs/ESTIMATOR.md "Losing the inertial velocity"): a second of
// that, and the velocity starts again from the wheels. Worst velocity error of O from
// 3 s after the sample to the end [m/s], and the restarts.
struct GlitchRun {
  double worst_error_mps = 0.0;
  long restarts = 0;
};

GlitchRun DriveThroughAnAccelerometerGlitch(const char* course, double glitch_mps2, double lost_after_s) {
  Scenario run;
  run.sim = sim::SimOptions{};
  sim::UseCalibratedSensors(&run.sim);
  run.sim.course = sim::BuiltinCourse(course).value();
  run.sim.seed = 3;
  run.sim.joint_encoders_enabled = false;
  run.est = EstimatorOptions{};
  run.est.use_joint_encoders = false;
  run.est.inertial_lost_after_s = lost_after_s;
  constexpr int kGlitchFrame = 1000;  // 5 s in: on step40 the front pod is on the riser
  run.edit_frame = [glitch_mps2](const sim::GroundTruth&, hw::SensorFrame& f, int k) {
    if (k == kGlitchFrame) f.body_imu.accel_mps2.x() += glitch_mps2;
  };
  GlitchRun r;
  run.check = [&r](const sim::GroundTruth& t, const EstimatorOutput& out, int k) {
    const Eigen::Vector3d v = sim::VelocityOfOInLevelHeading(t);
    if (k > kGlitchFrame + 600) {
      r.worst_error_mps =
          std::max(r.worst_error_mps, std::hypot(out.v_O_H_mps[0] - v.x(), out.v_O_H_mps[1] - v.z()));
    }
    r.restarts = out.inertial_restarts;
  };
  Drive(run);
  return r;
}

TEST(estimator_Estimator, OneAccelerometerSampleFarOffDoesNotLoseTheVelocity) {
  double worst_without = 0.0;
  for (const char* course : {"flat", "step40"}) {
    for (double glitch_mps2 : {60.0, -60.0, 120.0, -120.0}) {
      SCOPED_TRACE(std::string(course) + " " + std::to_string(glitch_mps2));
      const GlitchRun with = DriveThroughAnAccelerometerGlitch(course, glitch_mps2, 1.0);
      const GlitchRun without =
          DriveThroughAnAccelerometerGlitch(course, glitch_mps2, std::numeric_limits<double>::infinity());
      std::printf(
          "%s, %+.0f m/s^2 for one sample: worst velocity error %.3f m/s (%ld restart(s)); never "
          "restarted %.3f m/s\n",
          course, glitch_mps2, with.worst_error_mps, with.restarts, without.worst_error_mps);
      EXPECT_LT(with.worst_error_mps, 0.05);
      EXPECT_LE(with.restarts, 2);
      EXPECT_EQ(without.restarts, 0);
      worst_without = std::max(worst_without, without.worst_error_mps);
    }
  }
  EXPECT_GT(worst_without, 0.2) << "without the restart the velocity stays lost";
}

struct StallRun {
  double worst_error_mps = 0.0;  ///< from 1 s after the drive resumed
  long restarts = 0;
  double gamma_rms_deg = 0.0;  ///< pods in contact, from 3 s to the end
};

// rover-sim stopped for 0.9 s (an overloaded machine) while the rover drove at 0.3 m/s:
// the vehicle braked its wheels meanwhile, and rover-sim, on waking, steps the whole
// pause at once (the rover at rest after it) and sends it as one frame with seq + 1 and a
// stamp 0.9 s on; the vehicle's gate takes that for a clock step (a 5 ms stand-in dt,
// not continuous). The vehicle then drives off again, to the course's end.
StallRun DriveThroughAStalledDriver(const char* course, double stall_at_s, bool mark_the_gap) {
  sim::SimOptions so;
  sim::UseCalibratedSensors(&so);
  so.course = sim::BuiltinCourse(course).value();
  so.seed = 3;
  so.joint_encoders_enabled = false;
  sim::Simulator sim(so);
  EstimatorOptions eo;
  eo.use_joint_encoders = false;
  Estimator est(eo);
  StallRun r;
  est.Update(sim.LatestSensors());
  constexpr double kDtS = 0.005;
  constexpr double kStallS = 0.9;
  constexpr double kResumeS = 0.1;  // standing after the stall, then 0.4 s to full speed
  double stalled_at_s = -1.0;
  double se_gamma = 0.0;
  int n_gamma = 0;
  for (int k = 0; k < 6000 && sim.Truth().course_x_m < 5.5; ++k) {
    const double t_s = sim.Truth().time_s;
    const bool stall = stalled_at_s < 0.0 && t_s >= stall_at_s;
    if (stall) stalled_at_s = t_s;
    double speed_mps = 0.3;
    if (stalled_at_s >= 0.0) {
      speed_mps = 0.3 * std::clamp((t_s - stalled_at_s - kStallS - kResumeS) / 0.4, 0.0, 1.0);
    }
    EXPECT_EQ(sim.Step(sim.NoSlipWheelRates(stall ? 0.0 : speed_mps), stall ? kStallS : kDtS),
              sim::StepStatus::kOk);
    hw::SensorFrame frame = sim.LatestSensors();
    if (stall) {
      frame.dt_s = kDtS;
      frame.continuous = !mark_the_gap;
    }
    const EstimatorOutput& out = est.Update(frame);
    const sim::GroundTruth& t = sim.Truth();
    r.restarts = out.inertial_restarts;
    if (t.time_s < 3.0) continue;
    if (stalled_at_s >= 0.0 && t.time_s > stalled_at_s + kStallS + kResumeS + 1.0) {
      const Eigen::Vector3d v = sim::VelocityOfOInLevelHeading(t);
      r.worst_error_mps =
          std::max(r.worst_error_mps, std::hypot(out.v_O_H_mps[0] - v.x(), out.v_O_H_mps[1] - v.z()));
    }
    for (int j = 0; j < 3; ++j) {
      if (!t.in_contact[static_cast<std::size_t>(j)]) continue;
      const double g_true = j == 0 ? t.config.gamma0_rad : t.config.end_pod(j).gamma_rad;
      const double g_est = j == 0 ? out.gamma0_rad : out.pod(j).gamma_rad;
      const double e_deg = std::abs(std::remainder(g_est - g_true, 2.0 * rover::kPi)) / kDeg;
      se_gamma += e_deg * e_deg;
      ++n_gamma;
    }
  }
  r.gamma_rms_deg = std::sqrt(se_gamma / std::max(1, n_gamma));
  return r;
}

TEST(estimator_Estimator, AfterAStalledDriverTheVelocityStartsAgainFromTheWheels) {
  const StallRun marked = DriveThroughAStalledDriver("flat", 3.0, true);
  const StallRun unmarked = DriveThroughAStalledDriver("flat", 3.0, false);
  std::printf(
      "flat, 0.9 s stall at 3 s: worst velocity error %.3f m/s (%ld restart(s)); the gap taken as a 5 ms "
      "step %.3f m/s (%ld restart(s))\n",
      marked.worst_error_mps, marked.restarts, unmarked.worst_error_mps, unmarked.restarts);
  EXPECT_LT(marked.worst_error_mps, 0.03);
  EXPECT_EQ(marked.restarts, 0) << "the velocity was never lost";
  // Integrated over a 5 ms stand-in, the 0.3 m/s the rover lost in the pause are the
  // zero-velocity update's innovation, and through the velocity-bias correlation an
  // accelerometer bias: the velocity is lost once the rover drives off.
  EXPECT_GT(unmarked.worst_error_mps, 0.1);

  // On step40 the paths (and the terrain trace) are kept over the gap: a pod on the riser
  // is still on it. From 2 s (the front pod at the riser) to 9 s (the rear pod over it).
  const StallRun none = DriveThroughAStalledDriver("step40", 1e9, true);
  std::printf("step40 without a stall: gamma rms %.2f deg from 3 s\n", none.gamma_rms_deg);
  int lost_unmarked = 0;
  for (double at_s : {2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0}) {
    SCOPED_TRACE("step40, stall at " + std::to_string(at_s) + " s");
    const StallRun m = DriveThroughAStalledDriver("step40", at_s, true);
    const StallRun u = DriveThroughAStalledDriver("step40", at_s, false);
    std::printf(
        "step40, 0.9 s stall at %.0f s: velocity %.3f m/s, gamma rms %.2f deg (%ld restart(s)); the gap "
        "taken as a 5 ms step %.3f m/s, %.2f deg (%ld)\n",
        at_s, m.worst_error_mps, m.gamma_rms_deg, m.restarts, u.worst_error_mps, u.gamma_rms_deg, u.restarts);
    EXPECT_LT(m.worst_error_mps, 0.03);
    EXPECT_EQ(m.restarts, 0);
    EXPECT_LE(m.gamma_rms_deg, 3.0);
    lost_unmarked += u.restarts > 0 ? 1 : 0;
  }
  EXPECT_GE(lost_unmarked, 3) << "without the mark the velocity is lost";
}

}  // namespace
}  // namespace rover::estimator
