// The operator assistance on the vehicle's own estimate, in closed loop (the estimator's
// closed-loop harness: the vehicle's control step with config/vehicle.toml on the
// estimate, the simulator under it, joint encoders off, from rest): the memory takes
// every cycle's estimate as the vehicle's state thread hands it over, the predictor
// runs at the vehicle's prediction rate, and the truth only scores.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "closed_loop_harness.hpp"
#include "prediction_scorer.hpp"
#include "rover/sim/simulator.hpp"
#include "rover/vehicle/assistance.hpp"
#include "rover/vehicle/config.hpp"

namespace rover::assist {
namespace {

const vehicle::VehicleConfig& VehicleSettings() {
  return estimator::closed_loop::ShippedVehicleSettings(ROVER_SOURCE_DIR);
}

struct AssistedRun {
  testing::Score score;
  estimator::closed_loop::LoopResult loop;
};

// One closed-loop run from rest to x_end_m with the vehicle's assistance fed every cycle
// (as its state thread is); with `speed_assist` its limit reaches the controller.
AssistedRun Drive(const char* course, std::uint32_t seed, double x_end_m, bool speed_assist = false) {
  vehicle::VehicleConfig settings = VehicleSettings();
  settings.assist.speed_assist = speed_assist;
  vehicle::Assistance assistance(settings);
  testing::PredictionScorer scorer(settings.geometry);
  estimator::closed_loop::LoopRun run;
  run.course = course;
  run.seed = seed;
  run.x_end_m = x_end_m;
  run.duration_s = 40.0;
  run.on_cycle = [&](const sim::GroundTruth& t, vehicle::VehicleCycle& cycle) {
    if (assistance.Observe(cycle.output())) {
      scorer.OnPrediction(t, assistance.Predict(cycle.output(), testing::PoseOf(t)));
      if (speed_assist) {
        cycle.controller().SetAssistSpeedLimit(assistance.speed_limit().vx_max_mps,
                                               assistance.speed_limit().reason);
      }
    }
    scorer.OnTruth(t, assistance.memory(), assistance.predictor());
  };
  AssistedRun out;
  out.loop = estimator::closed_loop::DriveClosedLoop(settings, run);
  out.score = scorer.Finish();
  std::printf("%s seed %u on the estimate%s:\n%s", course, seed, speed_assist ? ", speed assistance on" : "",
              out.score.Describe().c_str());
  return out;
}

testing::Score DriveWithAssistance(const char* course, std::uint32_t seed, double x_end_m) {
  const AssistedRun r = Drive(course, seed, x_end_m);
  EXPECT_TRUE(r.loop.reached_end) << course << " seed " << seed;
  return r.score;
}

void ExpectEveryRiserAnnouncedInTime(const testing::Score& s, std::size_t min_contacts) {
  EXPECT_GE(s.contacts.size(), min_contacts);
  for (const testing::Contact& c : s.contacts) {
    EXPECT_GE(c.lead_s, 1.0) << (c.pod == 0 ? "central" : "rear") << " at t " << c.time_s;
    EXPECT_LE(std::abs(c.predicted_margin - c.computed_margin), 0.10 * c.computed_margin)
        << (c.pod == 0 ? "central" : "rear") << " at t " << c.time_s;
  }
  EXPECT_LE(s.WorstContactGammaErrorDeg(), 5.0);
  // Every sample against the truth when the rover got there: looser, the body pitch
  // the predictor holds is the estimate's (docs/ASSIST.md "What limits it").
  EXPECT_GT(s.compared, 500);
  EXPECT_LE(s.gamma_p95_deg, 12.0);
}

TEST(AssistClosedLoop, OnStep40TheCentralAndRearRisersAreAnnouncedASecondAhead) {
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(seed);
    ExpectEveryRiserAnnouncedInTime(DriveWithAssistance("step40", seed, 4.0), 2);
  }
}

TEST(AssistClosedLoop, OnStairsEveryRiserIsAnnouncedASecondAhead) {
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(seed);
    ExpectEveryRiserAnnouncedInTime(DriveWithAssistance("stairs", seed, 4.5), 6);
  }
}

// A side slope near tipping (40 deg of roll): the warning comes at least a second
// before the rover is at its least stable and before its stability is below the
// threshold, and the least predicted stability is what the rover then meets.
TEST(AssistClosedLoop, OnTheSideSlopeTheStabilityWarningPrecedesTheWorstMarginByASecond) {
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(seed);
    const testing::Score s = DriveWithAssistance("sidetip", seed, 6.5);
    ASSERT_GE(s.first_warning_s, 0.0);
    EXPECT_GE(s.worst_true_stability_s - s.first_warning_s, 1.0);
    // A prediction, not a reading: it warns before the rover's own stability is low.
    EXPECT_LT(s.first_warning_s, s.first_true_below_warn_s - 0.5);
    EXPECT_LT(s.worst_true_stability, VehicleSettings().assist.stability_critical);
    EXPECT_NEAR(s.min_predicted_stability, s.worst_true_stability, 0.05);
  }
}

// Speed assistance on: the rover stops before the slope's stability is critical and
// stands there (the operator overrides it to go on); off, the control is untouched:
// the same run with the prediction running and without it drive the same wheels.
TEST(AssistClosedLoop, SpeedAssistanceStopsShortOfCriticalStabilityAndOffItChangesNothing) {
  const vehicle::VehicleConfig& settings = VehicleSettings();
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(seed);
    const AssistedRun on = Drive("sidetip", seed, 6.5, true);
    EXPECT_FALSE(on.loop.reached_end);
    EXPECT_GT(on.score.worst_true_stability, settings.assist.stability_critical);
    EXPECT_GT(on.loop.final_course_x_m, 1.5);  // it drove onto the slope first
    const AssistedRun off = Drive("sidetip", seed, 6.5, false);
    estimator::closed_loop::LoopRun plain;
    plain.course = "sidetip";
    plain.seed = seed;
    plain.x_end_m = 6.5;
    plain.duration_s = 40.0;
    const estimator::closed_loop::LoopResult without =
        estimator::closed_loop::DriveClosedLoop(settings, plain);
    EXPECT_TRUE(off.loop.reached_end);
    EXPECT_EQ(off.loop.cycles, without.cycles);
    EXPECT_EQ(off.loop.travelled_m, without.travelled_m);
    EXPECT_EQ(off.loop.max_rate_step_radps, without.max_rate_step_radps);
    EXPECT_EQ(off.loop.rms_gamma_deg, without.rms_gamma_deg);
  }
}

}  // namespace
}  // namespace rover::assist
