// The operator assistance on the vehicle's own estimate, in closed loop (the estimator's
// closed-loop harness: the vehicle's control step with config/vehicle.toml on the
// estimate, the simulator under it, joint encoders off, from rest): the memory takes
// every cycle's estimate as the vehicle's state thread hands it over, the predictor
// runs at the vehicle's prediction rate, and the truth only scores.
#include <gtest/gtest.h>

#include <algorithm>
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
  /// The first "cannot climb" warning line and when it came (-1: none).
  std::string cannot_climb_line;
  double cannot_climb_s = -1.0;
  /// The plant: the most any pod stood stalled at a face it cannot climb [s], and the
  /// central axle's furthest course position [m].
  double stalled_s = 0.0;
  double max_central_axle_x_m = -1e9;
  sim::GroundTruth final_truth;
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
  AssistedRun out;
  run.on_cycle = [&](const sim::GroundTruth& t, vehicle::VehicleCycle& cycle) {
    if (std::any_of(t.climb_blocked.begin(), t.climb_blocked.end(), [](bool b) { return b; })) {
      out.stalled_s += t.time_s - out.final_truth.time_s;
    }
    out.max_central_axle_x_m = std::max(out.max_central_axle_x_m, t.p_WC[0].x());
    out.final_truth = t;
    if (assistance.Observe(cycle.output())) {
      scorer.OnPrediction(t, assistance.Predict(cycle.output(), testing::PoseOf(t)));
      const std::string line = assistance.warning().text.data();
      if (out.cannot_climb_s < 0.0 && line.find("(cannot climb)") != std::string::npos) {
        out.cannot_climb_s = t.time_s;
        out.cannot_climb_line = line;
      }
      if (speed_assist) {
        cycle.controller().SetAssistSpeedLimit(assistance.speed_limit().vx_max_mps,
                                               assistance.speed_limit().reason);
      }
    }
    scorer.OnTruth(t, assistance.memory(), assistance.predictor());
  };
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

// Speed assistance off, the control is untouched: the run with the prediction running
// drives the same wheels as the same run without it.
void ExpectTheSameControlAsWithoutThePrediction(const AssistedRun& off, const char* course,
                                                std::uint32_t seed, double x_end_m) {
  estimator::closed_loop::LoopRun plain;
  plain.course = course;
  plain.seed = seed;
  plain.x_end_m = x_end_m;
  plain.duration_s = 40.0;
  const estimator::closed_loop::LoopResult without =
      estimator::closed_loop::DriveClosedLoop(VehicleSettings(), plain);
  EXPECT_EQ(off.loop.cycles, without.cycles);
  EXPECT_EQ(off.loop.travelled_m, without.travelled_m);
  EXPECT_EQ(off.loop.max_rate_step_radps, without.max_rate_step_radps);
  EXPECT_EQ(off.loop.rms_gamma_deg, without.rms_gamma_deg);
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
    EXPECT_TRUE(off.loop.reached_end);
    ExpectTheSameControlAsWithoutThePrediction(off, "sidetip", seed, 6.5);
  }
}

// step30: the rear pod cannot climb a 0.30 m riser behind the others (eq. 11,
// docs/ASSIST.md "Climb margin"), and the plant stalls it there. The vehicle says so before the central pod
// meets the riser; with speed assistance it stops before the central pod's contact, its wheels at rest;
// without it the control is untouched and the rover ends stalled, wheels spinning against the riser.
TEST(AssistClosedLoop, OnAStepTheRearPodCannotClimbTheVehicleSaysSoAndStopsBeforeTheCentralPodTries) {
  const double riser_foot_x_m = 1.5 - VehicleSettings().geometry.wheel_radius_m;  // axle at the face (world)
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE(seed);
    const AssistedRun off = Drive("step30", seed, 5.0, false);
    EXPECT_FALSE(off.loop.reached_end);
    EXPECT_TRUE(off.final_truth.climb_blocked[model::kRearPod]);
    EXPECT_GT(off.stalled_s, 10.0);
    EXPECT_LT(off.final_truth.slip[model::kRearPod].longitudinal_mps, -0.2) << "the wheels spin against it";
    ASSERT_GE(off.cannot_climb_s, 0.0);
    EXPECT_NE(off.cannot_climb_line.find("rear pod meets a 0.30 m riser"), std::string::npos)
        << off.cannot_climb_line;
    double central_contact_s = -1.0;
    for (const testing::Contact& c : off.score.contacts) {
      if (c.pod == model::kCentralPod && central_contact_s < 0.0) central_contact_s = c.time_s;
    }
    ASSERT_GT(central_contact_s, 0.0);
    // Known once the front pod has traced over the riser's top, a little before the
    // central pod's contact, less the time the memory needs to see the top flatten.
    EXPECT_GE(central_contact_s - off.cannot_climb_s, 0.3) << off.cannot_climb_line;
    std::printf("step30 seed %u: \"%s\" %.2f s before the central pod's contact\n", seed,
                off.cannot_climb_line.c_str(), central_contact_s - off.cannot_climb_s);

    const AssistedRun on = Drive("step30", seed, 5.0, true);
    EXPECT_LT(on.max_central_axle_x_m, riser_foot_x_m) << "the central pod met the riser";
    EXPECT_GT(on.max_central_axle_x_m, riser_foot_x_m - 0.25) << "it stopped too early";
    EXPECT_EQ(on.stalled_s, 0.0);
    std::printf(
        "step30 seed %u, speed assistance on: the central axle stops %.3f m short of the riser's foot\n",
        seed, riser_foot_x_m - on.max_central_axle_x_m);
    for (const sim::PodSlip& slip : on.final_truth.slip) EXPECT_LT(std::abs(slip.longitudinal_mps), 0.01);
    EXPECT_LT(on.final_truth.v_WO_B.norm(), 0.01);

    ExpectTheSameControlAsWithoutThePrediction(off, "step30", seed, 5.0);
  }
}

// Speed assistance on, on the steps the rover can climb: it climbs them (the stairs'
// last tread, whose margin is below 1 on an edge lower than the axle, included).
TEST(AssistClosedLoop, SpeedAssistanceLetsTheRoverClimbTheStepsItCan) {
  for (const char* course : {"step40", "stairs"}) {
    for (std::uint32_t seed = 1; seed <= 5; ++seed) {
      SCOPED_TRACE(std::string(course) + " seed " + std::to_string(seed));
      const AssistedRun on = Drive(course, seed, 5.0, true);
      EXPECT_TRUE(on.loop.reached_end);
      EXPECT_EQ(on.stalled_s, 0.0);
    }
  }
}

}  // namespace
}  // namespace rover::assist
