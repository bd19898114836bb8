// The calibration procedure (rover/estimator/calibration_procedure.hpp) over the
// simulator's out-of-the-box IMUs on flat ground, as rover-vehicle --calibrate runs it.
#include "rover/estimator/calibration_procedure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "rover/common/units.hpp"
#include "rover/model/model.hpp"
#include "flat_ground.hpp"
#include "rover/sim/simulator.hpp"

namespace rover::estimator {
namespace {

using testing::Flat;
using testing::kDt;

// Runs the procedure over `sim` (the motion it asks for as the flat-floor wheel rates,
// unless `ignore_motion`: a blocked rover) until it ends or `limit_s` passes.
CalibrationProcedure RunProcedure(sim::Simulator& sim, const CalibrationProcedureOptions& options,
                                  double limit_s, bool ignore_motion = false) {
  CalibrationProcedure procedure(options, ImuCalibration{});
  ImuAligner aligner;
  CalibrationMotion motion;
  const model::Geometry geometry;
  for (int k = 0; k < static_cast<int>(limit_s / kDt); ++k) {
    if (ignore_motion) motion = {};
    EXPECT_EQ(sim.Step(model::PlanarFlatWheelRates(geometry, motion.vx_mps, 0.0, 0.0, motion.wz_radps), kDt),
              sim::StepStatus::kOk);
    hw::SensorFrame f = sim.LatestSensors();
    aligner.Align(&f);
    motion = procedure.Add(f);
    if (procedure.step() == CalibrationProcedure::Step::kDone ||
        procedure.step() == CalibrationProcedure::Step::kFailed) {
      break;
    }
  }
  return procedure;
}

// The procedure failed, and its status says why in these words.
void ExpectFailedSaying(const CalibrationProcedure& p, const std::string& words) {
  EXPECT_EQ(p.step(), CalibrationProcedure::Step::kFailed);
  EXPECT_NE(std::string(p.Status()).find(words), std::string::npos) << p.Status();
}

// The tilt each IMU's corrected accelerometer reads with the rover standing on level
// ground, the largest of the three [rad].
double WorstLevelTilt(sim::Simulator& sim, const ImuCalibration& calibration) {
  double worst = 0.0;
  Eigen::Vector3d sum[3] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  for (int k = 0; k < 400; ++k) {
    EXPECT_EQ(sim.Step(model::WheelRates::Zero(), kDt), sim::StepStatus::kOk);
    hw::SensorFrame f = sim.LatestSensors();
    CorrectFrame(calibration, &f);
    sum[0] += f.body_imu.accel_mps2;
    sum[1] += f.front_imu.accel_mps2;
    sum[2] += f.rear_imu.accel_mps2;
  }
  for (const Eigen::Vector3d& s : sum) worst = std::max(worst, std::atan2(s.head<2>().norm(), s.z()));
  return worst;
}

// At rest alone, a level IMU's horizontal offsets (20 mg, about 1.1 deg each) look like
// a tilt and stay; with the half turn they come out: the corrected accelerometers read
// level to the noise of the averages, in the same power-up.
TEST(estimator_CalibrationProcedure, TheTurnFindsTheAccelerometersHorizontalOffsets) {
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    CalibrationProcedureOptions options;
    options.rest_s = 5.0;
    sim::Simulator at_rest_sim(Flat(seed));
    const CalibrationProcedure at_rest = RunProcedure(at_rest_sim, options, 20.0);
    ASSERT_EQ(at_rest.step(), CalibrationProcedure::Step::kDone);
    options.turn = true;
    sim::Simulator turned_sim(Flat(seed));
    const CalibrationProcedure turned = RunProcedure(turned_sim, options, 60.0);
    ASSERT_EQ(turned.step(), CalibrationProcedure::Step::kDone) << turned.Status();
    EXPECT_NEAR(std::abs(turned.turned_rad()), kPi, 0.1);
    const double tilt_at_rest = WorstLevelTilt(at_rest_sim, at_rest.result());
    const double tilt_turned = WorstLevelTilt(turned_sim, turned.result());
    std::printf(
        "seed %u: level IMUs read a worst tilt of %.3f deg calibrated at rest, %.3f deg with the turn\n",
        seed, tilt_at_rest * kRadToDeg, tilt_turned * kRadToDeg);
    EXPECT_GT(tilt_at_rest, DegToRad(0.5));
    EXPECT_LT(tilt_turned, DegToRad(0.05));
  }
}

// A rover that does not turn (blocked, or its wheels slipping on the spot) fails the
// procedure, saying so, instead of writing offsets from two readings of one heading.
TEST(estimator_CalibrationProcedure, ARoverThatDoesNotTurnFailsAndSaysSo) {
  CalibrationProcedureOptions options;
  options.rest_s = 1.0;
  options.turn = true;
  sim::Simulator sim(Flat(1));
  const CalibrationProcedure p = RunProcedure(sim, options, 60.0, /*ignore_motion=*/true);
  ExpectFailedSaying(p, "did not turn");
  EXPECT_LT(std::abs(p.turned_rad()), DegToRad(5.0));
}

// The drive finds each IMU's turn about its frame's z, which no reading at rest shows:
// IMUs mounted 1.5, -1.0 and 2.0 deg off in yaw from what the config says (the kinder
// IMU model otherwise, so that turn is all there is to find), found within 0.15 deg,
// seeds 1-5.
TEST(estimator_CalibrationProcedure, TheDriveFindsEachImusYawAlignment) {
  const double yaw_deg[3] = {1.5, -1.0, 2.0};
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    sim::SimOptions so = Flat(seed);
    sim::UseCalibratedSensors(&so);
    for (std::size_t k = 0; k < 3; ++k) so.imu_mounting[k].rpy_FI_rad.z() = DegToRad(yaw_deg[k]);
    CalibrationProcedureOptions options;
    options.rest_s = 2.0;
    options.turn = true;
    options.drive = true;
    sim::Simulator sim(so);
    const CalibrationProcedure p = RunProcedure(sim, options, 90.0);
    ASSERT_EQ(p.step(), CalibrationProcedure::Step::kDone) << p.Status();
    double worst_deg = 0.0;
    for (std::size_t k = 0; k < 3; ++k) {
      const double error_deg = p.result().yaw_alignment_rad[k] * kRadToDeg - yaw_deg[k];
      EXPECT_LE(std::abs(error_deg), 0.15) << "seed " << seed << " imu " << k;
      worst_deg = std::max(worst_deg, std::abs(error_deg));
    }
    std::printf("seed %u: the drive's yaw alignments within %.3f deg of the mountings' turns\n", seed,
                worst_deg);
  }
}

// A rover that does not drive (blocked, its wheels slipping) fails the drive, saying so,
// instead of writing alignments from readings of no motion.
TEST(estimator_CalibrationProcedure, ARoverThatDoesNotDriveFailsAndSaysSo) {
  CalibrationProcedureOptions options;
  options.rest_s = 1.0;
  options.drive = true;
  sim::Simulator sim(Flat(1));
  const CalibrationProcedure p = RunProcedure(sim, options, 60.0, /*ignore_motion=*/true);
  ExpectFailedSaying(p, "did not drive");
}

// An IMU turned far beyond any board's misalignment is a mounting the config has wrong:
// the drive fails and says so rather than write it as an alignment.
TEST(estimator_CalibrationProcedure, AnImuFarOffItsConfiguredMountingFailsTheDrive) {
  sim::SimOptions so = Flat(3);
  so.imu_mounting[2].rpy_FI_rad.z() = DegToRad(8.0);
  CalibrationProcedureOptions options;
  options.rest_s = 1.0;
  options.drive = true;
  sim::Simulator sim(so);
  const CalibrationProcedure p = RunProcedure(sim, options, 60.0);
  ExpectFailedSaying(p, "more than 5 deg");
}

// Moving during an average restarts it and counts it, whichever average it is.
TEST(estimator_CalibrationProcedure, MovingDuringAnAverageRestartsIt) {
  CalibrationProcedureOptions options;
  options.rest_s = 1.0;
  CalibrationProcedure procedure(options, ImuCalibration{});
  sim::Simulator sim(Flat(2));
  model::WheelRates push;
  push << 0.5, 0.5, 0.5, 0.5, 0.5, 0.5;
  for (int k = 0; k < 500; ++k) {
    ASSERT_EQ(sim.Step(k >= 100 && k < 120 ? push : model::WheelRates::Zero(), kDt), sim::StepStatus::kOk);
    procedure.Add(sim.LatestSensors());
  }
  EXPECT_GE(procedure.restarts(), 1);
  EXPECT_EQ(procedure.step(), CalibrationProcedure::Step::kDone);
}

}  // namespace
}  // namespace rover::estimator
