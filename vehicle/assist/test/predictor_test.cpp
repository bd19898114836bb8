// The predictor on the simulator's truth: a plant driven at its own no-slip rates, the
// memory fed the true configuration and velocity, so that what is scored is the
// predictor's placement on the traced path, not the estimate (the closed-loop test
// scores that: assist_closed_loop_test.cpp).
#include "rover/assist/predictor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "prediction_scorer.hpp"
#include "rover/sim/simulator.hpp"
#include "rover/sim/terrain.hpp"

namespace rover::assist {
namespace {

constexpr double kDt = 0.005;

struct TruthRun {
  testing::Score score;
  Prediction last;
  double min_stability = 1.0;
};

// Drives `course` at 0.3 m/s for duration_s, predicting every 0.2 s.
TruthRun DriveOnTruth(const char* course, double duration_s, double vx_mps = 0.3) {
  sim::SimOptions o;
  o.course = sim::BuiltinCourse(course).value();
  o.sensor_noise = false;
  sim::Simulator sim(o);
  TerrainMemory memory(o.geometry);
  Predictor predictor(o.geometry);
  testing::PredictionScorer scorer(o.geometry);
  TruthRun run;
  memory.Update(testing::FromTruth(sim.Truth(), 0.0));
  for (int k = 0; k * kDt < duration_s; ++k) {
    // The vehicle's control law on the true configuration: the inverse model of the
    // forward command laid onto the central pod's ground, pitch rate zero.
    const model::Twist cmd(Eigen::Vector3d::Zero(), Eigen::Vector3d(vx_mps, 0.0, 0.0));
    const model::InverseResult inv = model::InverseVelocity(
        o.geometry, sim.Truth().config, model::AlongCentralGround(sim.Truth().config, cmd),
        o.geometry.wheel_rate_limit_radps);
    EXPECT_EQ(sim.Step(inv.wheel_rates_radps, kDt), sim::StepStatus::kOk);
    memory.Update(testing::FromTruth(sim.Truth(), kDt));
    if (k % 40 == 0) {
      const Prediction& p = predictor.Predict(memory, vx_mps, 0.0, testing::PoseOf(sim.Truth()), 0.3);
      scorer.OnPrediction(sim.Truth(), p);
      if (p.valid) run.min_stability = std::min(run.min_stability, p.min_stability);
    }
    scorer.OnTruth(sim.Truth(), memory, predictor);
  }
  run.score = scorer.Finish();
  run.last = predictor.prediction();
  std::printf("%s on truth:\n%s", course, run.score.Describe().c_str());
  return run;
}

TEST(Predictor, WithoutMemoryItSaysSoAndStillGivesTheCommandsPath) {
  const model::Geometry g;
  TerrainMemory memory(g);
  Predictor predictor(g);
  const Prediction& p = predictor.Predict(memory, 0.3, 0.1, Pose2{1.0, 2.0, 0.5}, 0.3);
  EXPECT_FALSE(p.valid);
  EXPECT_STREQ(p.reason, "no terrain memory yet");
  EXPECT_NEAR(p.path[0].x_m, 1.0, 1e-12);
  EXPECT_NEAR(p.path[kPathPoses - 1].yaw_rad, 0.5 + 0.2, 1e-9);  // 2 s at 0.1 rad/s
  // The arc of radius 3 m: after the 0.3 s round trip, 0.09 m along it.
  const double x = 1.0 + 3.0 * (std::sin(0.53) - std::sin(0.5));
  EXPECT_NEAR(p.after_round_trip.x_m, x, 1e-9);
}

TEST(Predictor, OnFlatGroundEverySampleIsTheFlatConfigurationAndOnlyTheFrontIsUnknown) {
  const model::Geometry g;
  TerrainMemory memory(g);
  EstimateSample s;
  s.valid = true;
  s.dt_s = 0.01;
  memory.Update(s);
  s.v_forward_mps = 0.3;
  for (int k = 0; k < 300; ++k) memory.Update(s);  // 0.9 m traced
  Predictor predictor(g);
  const Prediction& p = predictor.Predict(memory, 0.3, 0.0, Pose2{}, 0.0);
  ASSERT_TRUE(p.valid);
  ASSERT_EQ(p.n_samples, kMaxSamples);
  EXPECT_NEAR(p.samples[kMaxSamples - 1].distance_m, 1.5, 1e-9);
  EXPECT_NEAR(p.samples[10].time_s, 0.5 / 0.3, 1e-9);
  for (std::size_t k = 0; k < p.n_samples; ++k) {
    const PredictedSample& q = p.samples[k];
    ASSERT_TRUE(q.placed) << k;
    EXPECT_NEAR(q.config.front.alpha_rad, 0.0, 1e-6) << k;
    EXPECT_NEAR(q.config.rear.gamma_rad, 0.0, 1e-6) << k;
    EXPECT_NEAR(q.stability, 1.0, 1e-6) << k;
    EXPECT_FALSE(q.saturates);
    EXPECT_NEAR(q.wheel_demand_radps, 0.3 / g.wheel_radius_m, 1e-6);
    // The central axle 0.55 m behind the front one: beyond, the body's place is unknown.
    EXPECT_EQ(q.known[0], q.distance_m <= 0.55 + 1e-6) << k;
    EXPECT_EQ(q.known[2], q.known[0]) << k;
    EXPECT_EQ(q.known[1], k == 0) << k;  // ahead of the front axle nothing is known
  }
  EXPECT_NEAR(p.known_ahead_m, 0.55, 0.02);
  EXPECT_EQ(p.n_risers, 0u);
}

TEST(Predictor, OnStep40EveryRiserIsAnnouncedASecondAheadAndThePoseIsThePlants) {
  const TruthRun run = DriveOnTruth("step40", 12.0);
  int central = 0;
  int rear = 0;
  for (const testing::Contact& c : run.score.contacts) {
    (c.pod == 0 ? central : rear) += 1;
    EXPECT_GE(c.lead_s, 1.0) << c.pod;
    EXPECT_NEAR(c.final_height_m, 0.40, 0.02) << c.pod;
    EXPECT_LE(std::abs(c.predicted_margin - c.computed_margin), 0.10 * c.computed_margin) << c.pod;
  }
  EXPECT_EQ(central, 1);
  EXPECT_EQ(rear, 1);
  EXPECT_LE(run.score.WorstContactGammaErrorDeg(), 5.0);
  EXPECT_GT(run.score.compared, 1000);
  EXPECT_LE(run.score.gamma_p95_deg, 2.0);
  EXPECT_LE(run.score.alpha_p95_deg, 2.0);
}

TEST(Predictor, OnStairsEveryRiserIsAnnouncedASecondAhead) {
  const TruthRun run = DriveOnTruth("stairs", 20.0);
  EXPECT_GE(run.score.contacts.size(), 4u);
  for (const testing::Contact& c : run.score.contacts) {
    EXPECT_GE(c.lead_s, 1.0) << c.pod << " at " << c.time_s;
    EXPECT_LE(std::abs(c.predicted_margin - c.computed_margin), 0.10 * c.computed_margin) << c.pod;
  }
  EXPECT_LE(run.score.WorstContactGammaErrorDeg(), 5.0);
  EXPECT_LE(run.score.gamma_p95_deg, 2.0);
}

}  // namespace
}  // namespace rover::assist
