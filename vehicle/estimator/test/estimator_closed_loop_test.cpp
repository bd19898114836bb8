// The estimator in CLOSED LOOP, as the real vehicle runs it (the harness:
// test/support/closed_loop_harness.hpp): the vehicle's own control step with its
// settings (config/vehicle.toml) on the estimate, the simulator under it. Starts from
// rest, joint encoders disabled, sensor noise on.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "closed_loop_harness.hpp"
#include "rover/vehicle/config.hpp"

namespace rover::estimator {
namespace {

using closed_loop::Calibration;
using closed_loop::CourseSectionRun;
using closed_loop::CourseSummary;
using closed_loop::Describe;
using closed_loop::kSigmaThresholdsDeg;
using closed_loop::LoopResult;
using closed_loop::LoopRun;
using closed_loop::StartPhaseRun;

// The vehicle's settings as shipped: config/vehicle.toml over the defaults.
const vehicle::VehicleConfig& VehicleSettings() {
  return closed_loop::ShippedVehicleSettings(ROVER_SOURCE_DIR);
}

// One harness run with the vehicle's settings: every model input valid, every
// simulator step ok.
LoopResult DriveClosedLoop(const LoopRun& run) {
  const LoopResult r = closed_loop::DriveClosedLoop(VehicleSettings(), run);
  EXPECT_EQ(r.invalid_inputs, 0) << Describe(run, r);
  EXPECT_EQ(r.failed_steps, 0) << Describe(run, r);
  return r;
}

void ExpectAccurate(const LoopRun& run, const LoopResult& r) {
  SCOPED_TRACE(Describe(run, r));
  std::printf("%s\n", Describe(run, r).c_str());
  EXPECT_GT(r.gamma_samples, 500);
  EXPECT_LE(r.rms_alpha_deg, 0.5);
  EXPECT_LE(r.rms_beta_deg, 0.5);
  EXPECT_LE(r.rms_gamma_deg, 2.0);
}

TEST(estimator_ClosedLoop, FlatStraightFromRestFollowsTheCommand) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    LoopRun run;
    run.seed = seed;
    run.duration_s = 10.0;
    const LoopResult r = DriveClosedLoop(run);
    ExpectAccurate(run, r);
    // Forward progress of the body within 5% of the commanded distance (10 s at 0.3 m/s
    // after the 0.375 s ramp: 2.94 m); a gamma error of 10 deg costs ~1.5% already.
    EXPECT_NEAR(r.travelled_m, r.commanded_m, 0.05 * r.commanded_m);
    EXPECT_NEAR(r.final_course_x_m, r.commanded_m, 0.05 * r.commanded_m);
  }
}

TEST(estimator_ClosedLoop, FlatTurnFromRestFollowsTheCommand) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    LoopRun run;
    run.seed = seed;
    run.duration_s = 10.0;
    run.wz_radps = 0.2;
    // Set for the gravity-only IMU; beta with the BMI088 model here: docs/BENCHMARKS.md
    // "Estimator closed loop".
    run.legacy_imu = true;
    const LoopResult r = DriveClosedLoop(run);
    ExpectAccurate(run, r);
    EXPECT_NEAR(r.travelled_m, r.commanded_m, 0.05 * r.commanded_m);
  }
}

// The rover climbs with its own estimate: the vehicle's control law (forward laid onto
// the central pod's ground, then the inverse model on the estimate) and observer
// settings (config/vehicle.toml [estimator]: common sigma 0.1 m/s, level anchor 1.5 s
// on the end pods) from rest over the ramp, the step and the stairs, seeds 1..20. The
// contact-path elevations are kept within +-100 deg (inertial_filter.cpp,
// odometric_observer.cpp) so that a riser cannot turn gamma by half a turn and stall the
// rover there. Progress is asserted as a count with margin: the closed loop is chaotic
// (a tiny change of the observer's solver tolerance can turn step runs from climbing to
// stalling; docs/BENCHMARKS.md "The odometric observer").
TEST(estimator_ClosedLoop, ClimbsRamp15StepAndStairsFromRest) {
  for (const char* course : {"ramp15", "step40", "stairs"}) {
    int reached = 0;
    for (std::uint32_t seed = 1; seed <= 20; ++seed) {
      LoopRun run = CourseSectionRun(course, seed);
      const LoopResult r = DriveClosedLoop(run);
      std::printf("%s\n", Describe(run, r).c_str());
      if (r.reached_end) ++reached;
      // The 0.5 deg target, with a margin for a stairs seed that loses the common
      // rotation (docs/ESTIMATOR.md).
      EXPECT_LE(r.rms_beta_deg, 0.6) << Describe(run, r);
    }
    std::printf("%s: reached the end in %d of 20 seeds\n", course, reached);
    // With the margin above; the counts: docs/BENCHMARKS.md "Estimator closed loop".
    EXPECT_GE(reached, 18) << course;
  }
}

// The start delayed by 0 .. 0.30 s in 10 ms steps (the phase of the riser contacts
// against the sensor and control periods, as a live run's start gives it): when the
// central pod meets the riser the body pitches at once while the front pod rolls on at
// the top, and the pod IMU's accelerometer reads an impact (> 1.5 g). Its gyro sample
// counts all the same (docs/ESTIMATOR.md): dropped with the accelerometer's, the front
// axle's velocity would miss the pod's rotation for that sample and its gamma would be
// far off for one cycle at some start phases. The central pod is not asserted: its
// first sample after landing from a hop (contact again, the estimate still on the
// falling path) is far off, one sample a landing. The worst errors of the sweep:
// docs/BENCHMARKS.md "Estimator closed loop".
TEST(estimator_ClosedLoop, EndPodsHoldWhenTheCentralPodMeetsTheRiserAtAnyStartPhase) {
  double worst_front_deg = 0.0;
  double worst_rear_deg = 0.0;
  for (int i = 0; i <= 30; ++i) {
    const LoopRun run = StartPhaseRun("step40", 3, i);
    const LoopResult r = DriveClosedLoop(run);
    EXPECT_TRUE(r.reached_end) << "start delayed " << run.rest_s << " s";
    EXPECT_LE(r.max_gamma_pod_deg[1], 20.0) << "front, start delayed " << run.rest_s << " s";
    EXPECT_LE(r.max_gamma_pod_deg[2], 20.0) << "rear, start delayed " << run.rest_s << " s";
    worst_front_deg = std::max(worst_front_deg, r.max_gamma_pod_deg[1]);
    worst_rear_deg = std::max(worst_rear_deg, r.max_gamma_pod_deg[2]);
  }
  std::printf("worst in-contact gamma error over 31 start phases: front %.2f deg, rear %.2f deg\n",
              worst_front_deg, worst_rear_deg);
}

// On the ramp the closed loop holds gamma near its open-loop accuracy; with a
// body-frame forward velocity the rates disagree with the mechanism (a level body on a
// slope), every wheel slips alike and persistently, and gamma drifts far (the inertial
// velocity too: slip that every pod shares for seconds is inside its slip gate and
// pulls the fused velocity along). The terrain-trace anchor closes that on uniform
// ground: the following pods' axles are held on the traced slope whatever every wheel
// slips. The figures: docs/BENCHMARKS.md "Alternatives measured against the defaults".
TEST(estimator_ClosedLoop, RampGammaAlongTheGroundVersusBodyFrameForward) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    LoopRun run = CourseSectionRun("ramp15", seed);
    const LoopResult along = DriveClosedLoop(run);
    std::printf("along the ground: %s\n", Describe(run, along).c_str());
    EXPECT_TRUE(along.reached_end);
    EXPECT_LE(along.rms_alpha_deg, 0.5);
    EXPECT_LE(along.rms_beta_deg, 0.5);
    EXPECT_LE(along.rms_gamma_deg, 3.0) << Describe(run, along);
    run.along_ground = false;
    run.vehicle_cycle = false;  // the vehicle always drives along the ground
    const LoopResult body = DriveClosedLoop(run);
    std::printf("body-frame forward: %s\n", Describe(run, body).c_str());
    EXPECT_LE(body.rms_gamma_deg, 3.0) << Describe(run, body);
    run.terrain_trace = false;
    const LoopResult untraced = DriveClosedLoop(run);
    std::printf("body-frame forward, no terrain trace: %s\n", Describe(run, untraced).c_str());
    EXPECT_GT(untraced.rms_gamma_deg, 3.0 * along.rms_gamma_deg) << Describe(run, untraced);
  }
}

// With the TRUE configuration in the model (the observer only watching), the control
// law alone: along the ground the observer stays within a few degrees over the step and
// the stairs; a body-frame forward velocity makes the plant slip enough to cost it far
// more (docs/BENCHMARKS.md "Alternatives measured against the defaults"). (Open loop,
// estimator_test.cpp, drives the plant's own no-slip rates.)
TEST(estimator_ClosedLoop, ModelOnTrueConfigurationStepAndStairs) {
  for (const char* course : {"step40", "stairs"}) {
    for (std::uint32_t seed : {1u, 2u, 3u}) {
      LoopRun run = CourseSectionRun(course, seed);
      run.model_on_truth = true;
      // Set for the gravity-only IMU and the harness's own 200 Hz law; the figures,
      // also at the vehicle's 100 Hz cycle: docs/BENCHMARKS.md "Estimator open loop".
      run.legacy_imu = true;
      run.vehicle_cycle = false;
      const LoopResult r = DriveClosedLoop(run);
      std::printf("model on truth: %s\n", Describe(run, r).c_str());
      EXPECT_TRUE(r.reached_end);
      EXPECT_LE(r.rms_alpha_deg, 0.5);
      EXPECT_LE(r.rms_beta_deg, 0.5);
      EXPECT_LE(r.rms_gamma_deg, 5.0) << Describe(run, r);
    }
  }
}

// Seeds 1-20 of a course with the vehicle's settings (closed_loop::MeasureCourse: gamma
// RMS per pod, alpha/beta RMS, recovery, no-slip share, degraded share, calibration),
// every model input valid, every simulator step ok, and the inertial velocity never lost
// (docs/ESTIMATOR.md "Losing the inertial velocity": a restart is for faults, not for
// the ground). One test per course so that ctest runs them in parallel.
CourseSummary MeasureCourse(const char* course, double duration_s, double x_end_m = closed_loop::kUnset) {
  LoopRun base;
  if (!std::isnan(x_end_m)) base.x_end_m = x_end_m;
  const CourseSummary s = closed_loop::MeasureCourse(VehicleSettings(), course, duration_s, base);
  EXPECT_EQ(s.invalid_inputs, 0) << course;
  EXPECT_EQ(s.failed_steps, 0) << course;
  EXPECT_EQ(s.inertial_restarts, 0) << course;
  return s;
}

// What every course asserts: the wheel acceleration limit holds on every command
// (12 rad/s^2 x the control period) and the joints stay within the 0.5 deg target.
// Every course: the acceleration limit, alpha/beta, every pod scored on enough samples,
// the rover getting where it was sent (course distance within 10 % of the commanded),
// the worst in-contact sample of each pod [central, front, rear] within `worst_deg`
// (docs/BENCHMARKS.md "Estimator closed loop" has the figures these bounds are set at),
// and within 10 deg of the nearer of the truth and the frame's displacement (the
// truth's tangent at a kink turns before any motion along it exists:
// LoopResult::max_gamma_frame_limited_pod_deg).
void ExpectCommon(const CourseSummary& s, const std::array<double, 3>& worst_deg = {10.0, 10.0, 10.0}) {
  EXPECT_LE(s.worst_rate_step_radps,
            VehicleSettings().wheel_shaper.wheel_accel_limit_radps2 * s.control_period_s + 1e-9);
  EXPECT_LE(s.worst_alpha_beta_deg, 0.5);
  EXPECT_GE(s.fewest_pod_samples, 1500);
  EXPECT_GE(s.worst_progress, 0.9);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_LE(s.worst_sample_pod_deg[j], worst_deg[j]) << "pod " << j;
    EXPECT_LE(s.worst_frame_limited_pod_deg[j], 10.0) << "pod " << j;
  }
}

// The closed-loop targets (docs/ESTIMATOR.md "Inertial velocity", "The
// terrain trace"), seeds 1-20 each, on the vehicle's own control step (VehicleCycle at
// its 100 Hz loop rate, config/vehicle.toml), all asserted: gamma <= 3 deg on step40 and
// stairs, <= 2 deg on ramp15, flat, side, rough, sidetip, recovery <= 0.3 s,
// commands <= twice the no-slip rates, the acceleration limit (0.12 rad/s per 10 ms
// cycle), alpha/beta <= 0.5 deg, 20 of 20 at the end, and >= 95 % no-slip cycles on
// step40 and stairs. The degraded mode on an uncertain estimate is on
// (config/vehicle.toml 12 / 8 deg). What each course measured: docs/BENCHMARKS.md
// "Estimator closed loop".
TEST(estimator_ClosedLoopMeasure, Step40) {
  const CourseSummary s = MeasureCourse("step40", 30.0);
  ExpectCommon(s);
  EXPECT_EQ(s.reached, 20);
  EXPECT_EQ(s.seeds_rate_ratio_ok, 20);
  EXPECT_LE(s.worst_gamma_deg, 3.0);
  EXPECT_LE(s.worst_recovery_s, 0.3);
  EXPECT_GE(s.worst_no_slip_share, 0.95);
  // Calibration: a gamma error above 3 deg is rare (the pods on traced ground take the
  // trace's direction), where it happens (a pod on a riser) the sigma covers it, and
  // elsewhere the sigma raises no chronic alarm (figures: docs/BENCHMARKS.md "Gamma
  // uncertainty calibration").
  const Calibration& c = s.calibration;
  ASSERT_EQ(kSigmaThresholdsDeg[3], 5.0);
  EXPECT_LE(c.large, 0.01 * (c.large + c.small));
  EXPECT_GE(c.large_within_2sigma, 0.9 * c.large);
  EXPECT_LE(c.small_above[3], 0.2 * c.small);
}
TEST(estimator_ClosedLoopMeasure, Stairs) {
  const CourseSummary s = MeasureCourse("stairs", 30.0);
  ExpectCommon(s);
  EXPECT_EQ(s.reached, 20);
  EXPECT_EQ(s.seeds_rate_ratio_ok, 20);
  EXPECT_LE(s.worst_gamma_deg, 3.0);
  EXPECT_LE(s.worst_recovery_s, 0.3);
  EXPECT_GE(s.worst_no_slip_share, 0.95);
}
TEST(estimator_ClosedLoopMeasure, Ramp15) {
  const CourseSummary s = MeasureCourse("ramp15", 30.0);
  ExpectCommon(s, {10.0, 10.0, 13.0});  // the rear pod at the ramp's foot
  EXPECT_EQ(s.reached, 20);
  EXPECT_LE(s.worst_gamma_deg, 2.0);
  EXPECT_GE(s.worst_no_slip_share, 0.95);
}
TEST(estimator_ClosedLoopMeasure, Flat) {
  const CourseSummary s = MeasureCourse("flat", 10.0);
  ExpectCommon(s);
  EXPECT_LE(s.worst_gamma_deg, 2.0);
  // No false alarm on flat ground, the start from rest included: sigma > 6 deg on at
  // most 1 % of the samples (docs/BENCHMARKS.md "Gamma uncertainty calibration").
  ASSERT_EQ(kSigmaThresholdsDeg[4], 6.0);
  EXPECT_LE(s.calibration.small_above[4] + s.calibration.large_above[4],
            0.01 * (s.calibration.small + s.calibration.large));
}
TEST(estimator_ClosedLoopMeasure, Side) {
  // Past the plank and the dip: the rear axle leaves the dip at O = 9.05 m.
  const CourseSummary s = MeasureCourse("side", 40.0, 9.5);
  ExpectCommon(s, {11.0, 10.0, 11.0});
  EXPECT_EQ(s.reached, 20);
  EXPECT_LE(s.worst_gamma_deg, 2.0);
}
TEST(estimator_ClosedLoopMeasure, Rough) {
  const CourseSummary s = MeasureCourse("rough", 10.0);
  ExpectCommon(s);
  EXPECT_LE(s.worst_gamma_deg, 2.0);
}
// A cross slope rising to 40 deg of roll and back, the course nearest the 2 deg target:
// while the roll changes, the simulator's axles swing sideways about O and the pods'
// joints, and the estimate reads the vertical share of that swing as a change of
// contact angle (docs/BENCHMARKS.md "Estimator closed loop").
TEST(estimator_ClosedLoopMeasure, Sidetip) {
  const CourseSummary s = MeasureCourse("sidetip", 30.0);
  ExpectCommon(s);
  EXPECT_EQ(s.reached, 20);
  EXPECT_LE(s.worst_gamma_deg, 2.0);
}
// Descents: down a 0.15 m drop and a 15 deg ramp.
TEST(estimator_ClosedLoopMeasure, Drop15) {
  const CourseSummary s = MeasureCourse("drop15", 30.0);
  ExpectCommon(s);
  EXPECT_EQ(s.reached, 20);
  EXPECT_EQ(s.seeds_rate_ratio_ok, 20);
  EXPECT_LE(s.worst_gamma_deg, 2.0);
  EXPECT_GE(s.worst_no_slip_share, 0.95);
}
TEST(estimator_ClosedLoopMeasure, Ramp15Down) {
  const CourseSummary s = MeasureCourse("ramp15down", 30.0);
  ExpectCommon(s, {10.0, 14.0, 10.0});  // the front pod at the ramp's foot
  EXPECT_EQ(s.reached, 20);
  EXPECT_LE(s.worst_gamma_deg, 2.0);
  EXPECT_GE(s.worst_no_slip_share, 0.95);
}

}  // namespace
}  // namespace rover::estimator

namespace rover::estimator {
namespace {

// IMUs out of the box (docs/SENSORS.md): the vehicle's start-up calibration takes out
// the gyro offsets (up to several deg/s) before the estimate is trusted. On the stairs,
// seeds 1-6, the worst pod's gamma RMS with and without it (docs/BENCHMARKS.md "IMUs out
// of the box" has seeds 1-20 on three courses). The accelerometers' horizontal offsets
// are left: the next test takes them out.
TEST(estimator_ClosedLoop, TheStartUpCalibrationTakesOutTheGyroOffsets) {
  auto median_worst_pod = [](double startup_s) {
    std::vector<double> worst;
    for (std::uint32_t seed = 1; seed <= 6; ++seed) {
      LoopRun run = CourseSectionRun("stairs", seed);
      run.sim_imu = "datasheet";
      run.startup_calibration_s = startup_s;
      const LoopResult r = DriveClosedLoop(run);
      worst.push_back(*std::max_element(r.rms_gamma_pod_deg.begin(), r.rms_gamma_pod_deg.end()));
    }
    std::sort(worst.begin(), worst.end());
    return 0.5 * (worst[2] + worst[3]);
  };
  const double with = median_worst_pod(closed_loop::kUnset);  // the vehicle's 1 s
  const double without = median_worst_pod(0.0);
  std::printf(
      "stairs, IMUs out of the box, seeds 1-6: worst pod gamma RMS median %.2f deg with the start-up "
      "calibration, %.2f deg without\n",
      with, without);
  EXPECT_LT(with, 5.0);
  EXPECT_GT(without, 3.0 * with);
}

// IMUs that sample apart (0, 2 and 4 ms before the stamp, as out of the box; the
// calibrated model otherwise) against the same IMUs sampled together, step40 seeds 1-6:
// the aligner brings the samples to one instant, and the joint filters allow for what a
// line between two frames cannot follow (the pulses of a stepped wheel command while the
// rover speeds up). Without that allowance the front pod's tilt comparison is rejected
// through the start and its estimate jumps when the filter re-opens.
TEST(estimator_ClosedLoop, ImusSampledApartHoldTheEstimateAsImusSampledTogether) {
  double worst_together = 0.0;
  double worst_apart = 0.0;
  double ab_together = 0.0;
  double ab_apart = 0.0;
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    for (const bool apart : {false, true}) {
      LoopRun run = CourseSectionRun("step40", seed);
      run.sim_imu = "calibrated";
      run.sim_imu_time_offset_s =
          apart ? std::array<double, 3>{0.0, 0.002, 0.004} : std::array<double, 3>{0.0, 0.0, 0.0};
      const LoopResult r = DriveClosedLoop(run);
      EXPECT_TRUE(r.reached_end) << "seed " << seed;
      const double worst = *std::max_element(r.max_gamma_pod_deg.begin() + 1, r.max_gamma_pod_deg.end());
      const double ab = std::max(r.rms_alpha_deg, r.rms_beta_deg);
      (apart ? worst_apart : worst_together) = std::max(apart ? worst_apart : worst_together, worst);
      (apart ? ab_apart : ab_together) = std::max(apart ? ab_apart : ab_together, ab);
    }
  }
  std::printf(
      "step40 seeds 1-6, end pods' worst in-contact gamma error: %.2f deg sampled together, %.2f deg "
      "apart; alpha / beta RMS worst seed %.2f / %.2f deg\n",
      worst_together, worst_apart, ab_together, ab_apart);
  EXPECT_LE(worst_apart, worst_together + 1.0);
  EXPECT_LE(ab_apart, ab_together + 0.1);
}

// The calibration file of the procedure with the half turn (rover-vehicle --calibrate
// --calibrate-turn, made in another power-up of the same IMUs) takes out what a level
// IMU reads as a tilt: the accelerometers' horizontal offsets and the level share of
// their misalignment. Step40 and stairs, seeds 1-6, IMUs out of the box, the start-up
// calibration in both: the worst seed's alpha / beta RMS and the worst pod's gamma RMS
// median, with the file and without it.
TEST(estimator_ClosedLoop, TheCalibrationFileWithTheTurnTakesOutTheAccelerometerOffsets) {
  struct Figures {
    double alpha_beta_deg = 0.0;
    double median_gamma_deg = 0.0;
  };
  auto measure = [](const char* course, bool file) {
    Figures f;
    std::vector<double> worst;
    for (std::uint32_t seed = 1; seed <= 6; ++seed) {
      LoopRun run = CourseSectionRun(course, seed);
      run.sim_imu = "datasheet";
      run.calibration_file = file;
      const LoopResult r = DriveClosedLoop(run);
      EXPECT_TRUE(r.reached_end) << course << " seed " << seed;
      f.alpha_beta_deg = std::max({f.alpha_beta_deg, r.rms_alpha_deg, r.rms_beta_deg});
      worst.push_back(*std::max_element(r.rms_gamma_pod_deg.begin(), r.rms_gamma_pod_deg.end()));
    }
    std::sort(worst.begin(), worst.end());
    f.median_gamma_deg = 0.5 * (worst[2] + worst[3]);
    return f;
  };
  for (const char* course : {"step40", "stairs"}) {
    const Figures with = measure(course, true);
    const Figures without = measure(course, false);
    std::printf(
        "%s, IMUs out of the box, seeds 1-6: alpha/beta RMS worst seed %.2f deg with the calibration file, "
        "%.2f without; worst pod gamma RMS median %.2f / %.2f deg\n",
        course, with.alpha_beta_deg, without.alpha_beta_deg, with.median_gamma_deg, without.median_gamma_deg);
    EXPECT_LT(with.alpha_beta_deg, 1.0) << course;
    EXPECT_GT(without.alpha_beta_deg, 2.0 * with.alpha_beta_deg) << course;
    EXPECT_LT(with.median_gamma_deg, 2.0) << course;
  }
}

namespace {

// Seeds 1-6 of `course` on IMUs out of the box with the calibration procedure's file,
// each run as `vary` sets it: the worst seed's alpha / beta RMS [deg]. Every run reaches
// the end.
double WorstAlphaBetaWithTheFileDeg(const char* course, const std::function<void(LoopRun&)>& vary) {
  double worst = 0.0;
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    LoopRun run = CourseSectionRun(course, seed);
    run.sim_imu = "datasheet";
    run.calibration_file = true;
    vary(run);
    const LoopResult r = DriveClosedLoop(run);
    EXPECT_TRUE(r.reached_end) << course << " seed " << seed;
    worst = std::max({worst, r.rms_alpha_deg, r.rms_beta_deg});
  }
  return worst;
}

}  // namespace

// The start-up calibration's zero of the joints (the rover stands on one plane) takes
// out what the file cannot: the change of the pods' horizontal accelerometer offsets
// against the body's since the power-up the file was made in, which reads as a joint
// angle. Flat, step40 and stairs, seeds 1-6, IMUs out of the box with the file: the
// worst seed's alpha / beta RMS with the zero and without it.
TEST(estimator_ClosedLoop, TheJointsZeroAtStartTakesOutThePowerUpsOffsetChange) {
  for (const char* course : {"flat", "step40", "stairs"}) {
    const double with = WorstAlphaBetaWithTheFileDeg(course, [](LoopRun& run) { run.joint_zero = true; });
    const double without = WorstAlphaBetaWithTheFileDeg(course, [](LoopRun& run) { run.joint_zero = false; });
    std::printf(
        "%s, IMUs out of the box with the file, seeds 1-6: alpha/beta RMS worst seed %.2f deg with the "
        "joints' zero at start, %.2f without\n",
        course, with, without);
    EXPECT_LT(with, 0.6) << course;
    EXPECT_LT(with, 0.9 * without) << course;
  }
}

// The calibration procedure's drive finds each IMU's yaw alignment (the board's turn in
// its mounting about z, and the coupling of x into y), which a level IMU cannot read:
// tilted, the rover reads part of its roll as pitch and of its pitch as roll. The stairs
// (31 deg of pitch) and sidetip (40 deg of roll), seeds 1-6, IMUs out of the box with the
// file: the worst seed's alpha / beta RMS with the drive in the procedure and without.
TEST(estimator_ClosedLoop, TheCalibrationDriveTakesOutTheImusYawAlignment) {
  for (const char* course : {"stairs", "sidetip"}) {
    const double with =
        WorstAlphaBetaWithTheFileDeg(course, [](LoopRun& run) { run.calibration_drive = true; });
    const double without =
        WorstAlphaBetaWithTheFileDeg(course, [](LoopRun& run) { run.calibration_drive = false; });
    std::printf(
        "%s, IMUs out of the box with the file, seeds 1-6: alpha/beta RMS worst seed %.2f deg with the "
        "procedure's drive, %.2f without\n",
        course, with, without);
    EXPECT_LE(with, 0.5) << course;
    EXPECT_LT(with, 0.8 * without) << course;
  }
}

// IMUs sampled apart (0, 2, 4 ms): where another pod's velocity changes at once (the
// central pod landing behind the front pod, a riser under it), the gyros' relative rate
// is off for a frame and the front axle's velocity v_O + a_1 swings while the pod rolls
// on; its own accelerometer did not feel that, so the swing is not believed. Seeds 1-20,
// IMUs out of the box with the calibration file: the front pod's worst in-contact
// sample (docs/BENCHMARKS.md "IMUs out of the box" has it with the swing believed).
TEST(estimator_ClosedLoop, AnEndPodsPathDoesNotTurnByAChangeItsAccelerometerDidNotFeel) {
  LoopRun base;
  base.sim_imu = "datasheet";
  base.calibration_file = true;
  const CourseSummary drop = closed_loop::MeasureCourse(VehicleSettings(), "drop15", 30.0, base);
  const CourseSummary stairs = closed_loop::MeasureCourse(VehicleSettings(), "stairs", 30.0, base);
  std::printf(
      "IMUs out of the box, seeds 1-20: the front pod's worst in-contact sample %.1f deg on drop15, "
      "%.1f on the stairs\n",
      drop.worst_sample_pod_deg[1], stairs.worst_sample_pod_deg[1]);
  EXPECT_LE(drop.worst_sample_pod_deg[1], 10.0);
  EXPECT_LE(stairs.worst_sample_pod_deg[1], 10.0);
  EXPECT_EQ(drop.reached, 20);
  EXPECT_EQ(stairs.reached, 20);
}

// While the central pod falls from the drop the front pod all but stands and the body
// pivots about it: v_O + a_1 is a small difference of large velocities, which the IMUs'
// errors out of the box turn by over 15 degrees, and its direction is held until the
// landing is over. Drop15, seeds 1-20, IMUs out of the box with the calibration file:
// the front pod's worst in-contact sample and the worst pod's gamma RMS (worst seed),
// with the hold and without it.
TEST(estimator_ClosedLoop, APathDirectionIsHeldWhileItsAxleVelocityIsASmallDifferenceOfLargeOnes) {
  LoopRun base;
  base.sim_imu = "datasheet";
  base.calibration_file = true;
  const CourseSummary held = closed_loop::MeasureCourse(VehicleSettings(), "drop15", 30.0, base);
  base.hold_ill_conditioned_direction = false;
  const CourseSummary not_held = closed_loop::MeasureCourse(VehicleSettings(), "drop15", 30.0, base);
  std::printf(
      "drop15, IMUs out of the box, seeds 1-20: the front pod's worst in-contact sample %.1f deg with the "
      "hold, %.1f without; worst pod gamma RMS, worst seed %.2f / %.2f deg\n",
      held.worst_sample_pod_deg[1], not_held.worst_sample_pod_deg[1], held.worst_gamma_deg,
      not_held.worst_gamma_deg);
  EXPECT_LE(held.worst_sample_pod_deg[1], 10.0);
  EXPECT_GT(not_held.worst_sample_pod_deg[1], 1.5 * held.worst_sample_pod_deg[1]);
  EXPECT_LE(held.worst_gamma_deg, not_held.worst_gamma_deg);
  EXPECT_EQ(held.reached, 20);
}

// The wheels' vibration (docs/SENSORS.md) is what the joint filters would read as tilt;
// the vehicle's canceller takes it out.
// Flat and step40, seeds 1-6, IMUs out of the box with the calibration file: the worst
// pod's gamma RMS median with the canceller and without it.
TEST(estimator_ClosedLoop, TheVibrationCancellerKeepsTheWheelsVibrationOutOfTheEstimate) {
  vehicle::VehicleConfig without_canceller = VehicleSettings();
  without_canceller.imu.vibration_cycles_per_rev = 0.0;
  auto median_gamma_deg = [](const vehicle::VehicleConfig& settings, const char* course) {
    std::vector<double> worst;
    for (std::uint32_t seed = 1; seed <= 6; ++seed) {
      LoopRun run = CourseSectionRun(course, seed);
      run.sim_imu = "datasheet";
      run.calibration_file = true;
      const LoopResult r = closed_loop::DriveClosedLoop(settings, run);
      EXPECT_TRUE(r.reached_end || std::string(course) == "flat") << course << " seed " << seed;
      worst.push_back(*std::max_element(r.rms_gamma_pod_deg.begin(), r.rms_gamma_pod_deg.end()));
    }
    std::sort(worst.begin(), worst.end());
    return 0.5 * (worst[2] + worst[3]);
  };
  for (const char* course : {"flat", "step40"}) {
    const double with = median_gamma_deg(VehicleSettings(), course);
    const double without = median_gamma_deg(without_canceller, course);
    std::printf(
        "%s, IMUs out of the box, seeds 1-6: worst pod gamma RMS median %.2f deg with the vibration "
        "canceller, %.2f without\n",
        course, with, without);
    EXPECT_LT(with, 0.8) << course;
    EXPECT_GT(without, 1.3 * with) << course;
  }
}

}  // namespace
}  // namespace rover::estimator

namespace rover::estimator {
namespace {

// IMUs mounted turned and off their frames' points, with the vehicle's config saying so:
// the frame correction puts every sample back into its frame, and the estimate holds as
// on IMUs mounted at the points (step40, seeds 1-3).
TEST(estimator_ClosedLoop, MountedImusHoldTheEstimateWhenTheConfigNamesTheMounting) {
  vehicle::VehicleConfig mounted = VehicleSettings();
  mounted.imu.calibration.mounting[0].rpy_FI_rad = {0.0, 0.0, kPi / 2.0};
  mounted.imu.calibration.mounting[0].p_FI_F_m = {0.10, -0.05, 0.08};
  mounted.imu.calibration.mounting[1].rpy_FI_rad = {kPi, 0.0, 0.0};  // upside down
  mounted.imu.calibration.mounting[1].p_FI_F_m = {-0.05, 0.12, 0.03};
  mounted.imu.calibration.mounting[2].rpy_FI_rad = {0.0, 0.3, -2.0};
  mounted.imu.calibration.mounting[2].p_FI_F_m = {0.04, -0.10, 0.06};
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    LoopRun run = CourseSectionRun("step40", seed);
    const LoopResult plain = DriveClosedLoop(run);
    const LoopResult r = closed_loop::DriveClosedLoop(mounted, run);
    std::printf("mounted: %s\n", Describe(run, r).c_str());
    EXPECT_TRUE(r.reached_end);
    EXPECT_LE(r.rms_gamma_deg, plain.rms_gamma_deg + 0.2);
    EXPECT_LE(std::max(r.rms_alpha_deg, r.rms_beta_deg), 0.5);
  }
}

// Turning while climbing and on rough and side ground (vx 0.3 m/s, wz +-0.1 rad/s, from
// rest), seeds 1-5 each, on the calibrated IMUs and on IMUs out of the box with the file
// of the half-turn calibration: docs/BENCHMARKS.md "Turning and a plant off its config".
// The terrain trace holds the following pods on a turn this gentle (the rear axle on the
// front axle's circle, the central one 5 cm inside it).
TEST(estimator_ClosedLoop, TurningMissions) {
  for (const bool out_of_the_box : {false, true}) {
    for (const char* course : {"side", "rough", "step40"}) {
      for (double wz : {0.1, -0.1}) {
        double worst_rms = 0.0;
        double worst_ab = 0.0;
        double worst_sample = 0.0;
        double worst_frame_limited = 0.0;
        for (std::uint32_t seed = 1; seed <= 5; ++seed) {
          LoopRun run;
          run.course = course;
          run.seed = seed;
          run.wz_radps = wz;
          run.duration_s = 20.0;
          run.x_end_m = 5.5;
          if (out_of_the_box) {
            run.sim_imu = "datasheet";
            run.calibration_file = true;
          }
          const LoopResult r = DriveClosedLoop(run);
          for (double e : r.rms_gamma_pod_deg) worst_rms = std::max(worst_rms, e);
          worst_ab = std::max({worst_ab, r.rms_alpha_deg, r.rms_beta_deg});
          worst_sample = std::max(worst_sample, r.max_gamma_deg);
          for (double e : r.max_gamma_frame_limited_pod_deg)
            worst_frame_limited = std::max(worst_frame_limited, e);
          EXPECT_GE(*std::min_element(r.gamma_pod_samples.begin(), r.gamma_pod_samples.end()), 1000);
          EXPECT_TRUE(r.reached_end) << course << " wz " << wz << " seed " << seed;
          EXPECT_EQ(r.inertial_restarts, 0) << course << " wz " << wz << " seed " << seed;
        }
        std::printf(
            "turning %s wz %+.1f %s: worst pod gamma RMS %.2f deg, worst sample %.2f deg (frame-limited "
            "%.2f), alpha/beta %.2f deg (seeds 1-5)\n",
            course, wz, out_of_the_box ? "out of the box + file" : "calibrated", worst_rms, worst_sample,
            worst_frame_limited, worst_ab);
        EXPECT_LE(worst_rms, out_of_the_box ? 2.5 : 2.0) << course << " wz " << wz;
        // Out of the box, the side course's plank met at a slant: the body's roll changes
        // while the axles' paths are apart, so no level anchor holds the vertical
        // velocity against the accelerometers' misalignment for a second before the
        // ramp's foot (docs/BENCHMARKS.md "Turning and a plant off its config").
        const bool plank_out_of_the_box = out_of_the_box && std::string(course) == "side";
        EXPECT_LE(worst_frame_limited, plank_out_of_the_box ? 15.0 : 10.0) << course << " wz " << wz;
        EXPECT_LE(worst_ab, 1.0) << course << " wz " << wz;
      }
    }
  }
}

// The simulator's mechanism 2 % larger than the vehicle's config says (every length):
// the estimate still holds: the worst pod's gamma RMS within 1.5 deg (step40 and
// stairs, seeds 1-5; docs/BENCHMARKS.md "Turning and a plant off its config").
TEST(estimator_ClosedLoop, APlantTwoPercentOffItsConfig) {
  for (const char* course : {"step40", "stairs"}) {
    for (double scale : {1.02, 0.98}) {
      double worst_rms = 0.0;
      for (std::uint32_t seed = 1; seed <= 5; ++seed) {
        LoopRun run = CourseSectionRun(course, seed);
        run.sim_geometry_scale = scale;
        const LoopResult r = DriveClosedLoop(run);
        for (double e : r.rms_gamma_pod_deg) worst_rms = std::max(worst_rms, e);
        EXPECT_TRUE(r.reached_end) << course << " scale " << scale << " seed " << seed;
      }
      std::printf("geometry x%.2f %s: worst pod gamma RMS %.2f deg (seeds 1-5)\n", scale, course, worst_rms);
      EXPECT_LE(worst_rms, 1.5) << course << " scale " << scale;
    }
  }
}

}  // namespace
}  // namespace rover::estimator
