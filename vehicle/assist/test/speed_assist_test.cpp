// Speed assistance on hand-made predictions: where it stops, where it slows, what it
// leaves alone.
#include "rover/assist/speed_assist.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace rover::assist {
namespace {

Prediction Flat(double stability = 1.0) {
  Prediction p;
  p.valid = true;
  p.n_samples = kMaxSamples;
  for (std::size_t k = 0; k < kMaxSamples; ++k) {
    PredictedSample& s = p.samples[k];
    s.distance_m = 0.05 * static_cast<double>(k);
    s.placed = true;
    s.known = {k <= 11, k == 0, k <= 11};
    s.stability = stability;
  }
  return p;
}

// The speed from which the rover, going on at it until the next prediction (0.2 s),
// then braking at 1.5 m/s^2, stops within d [m]: v 0.2 + v^2 / 3 = d.
double StopSpeed(double d) {
  const double aT = 1.5 * 0.2;
  return std::sqrt(aT * aT + 2.0 * 1.5 * d) - aT;
}

TEST(SpeedAssist, TheLimitLeavesRoomForTheTimeItStands) {
  SpeedAssist a;
  Prediction p = Flat();
  p.n_risers = 1;
  p.risers[0].distance_m = 1.10;
  p.risers[0].known_at_contact = true;
  p.risers[0].climb.climbable = false;
  const double v = a.Update(p).vx_max_mps;
  EXPECT_NEAR(v * 0.2 + v * v / (2.0 * 1.5), 1.0, 1e-12);  // 0.1 m short
  SpeedAssistOptions instant;
  instant.update_period_s = 0.0;
  EXPECT_NEAR(SpeedAssist(instant).Update(p).vx_max_mps, std::sqrt(2.0 * 1.5 * 1.0), 1e-12);
}

TEST(SpeedAssist, NothingAheadLeavesTheSpeedAlone) {
  SpeedAssist a;
  EXPECT_TRUE(std::isinf(a.Update(Flat()).vx_max_mps));
  Prediction invalid = Flat(0.0);
  invalid.valid = false;
  EXPECT_TRUE(std::isinf(a.Update(invalid).vx_max_mps));
}

TEST(SpeedAssist, ARiserAPodCannotClimbStopsTheRoverAMarginShortOfIt) {
  SpeedAssist a;
  Prediction p = Flat();
  p.n_risers = 1;
  p.risers[0].pod = 0;
  p.risers[0].distance_m = 0.60;
  p.risers[0].placed = true;
  p.risers[0].known_at_contact = true;
  p.risers[0].climb.climbable = false;
  const SpeedLimit& l = a.Update(p);
  EXPECT_NEAR(l.vx_max_mps, StopSpeed(0.50), 1e-12);  // stops 0.1 m short at 1.5 m/s^2
  EXPECT_EQ(std::string(l.reason), "speed assistance: stopping before a riser a pod cannot climb");
  p.risers[0].distance_m = 0.05;  // within the margin: stand still
  EXPECT_EQ(a.Update(p).vx_max_mps, 0.0);
  p.risers[0].known_at_contact = false;  // its contact configuration not on traced ground yet
  EXPECT_TRUE(std::isinf(a.Update(p).vx_max_mps));
  p.risers[0].known_at_contact = true;
  p.risers[0].climb.climbable = true;  // a riser it can climb: no limit
  EXPECT_TRUE(std::isinf(a.Update(p).vx_max_mps));
}

// A riser the rear pod cannot climb stops the rover before the central pod meets it,
// not only before the rear pod: the central pod up and the rear pod stuck would leave
// the rover straddling the riser. Another riser's central pod is not this one's.
TEST(SpeedAssist, ARiserTheRearPodCannotClimbStopsTheRoverBeforeTheCentralPodMeetsIt) {
  SpeedAssist a;
  Prediction p = Flat();
  p.n_risers = 2;
  p.risers[0].pod = 0;
  p.risers[0].x_m = 3.26;
  p.risers[0].distance_m = 0.60;
  p.risers[0].known_at_contact = true;
  p.risers[0].climb.climbable = true;
  p.risers[1].pod = 2;
  p.risers[1].x_m = 3.27;
  p.risers[1].distance_m = 1.15;
  p.risers[1].known_at_contact = true;
  p.risers[1].climb.climbable = false;
  EXPECT_NEAR(a.Update(p).vx_max_mps, StopSpeed(0.50), 1e-12);
  p.risers[0].x_m = 2.0;  // the central pod's riser is another one
  EXPECT_NEAR(a.Update(p).vx_max_mps, StopSpeed(1.05), 1e-12);
  p.n_risers = 1;  // the central pod is past it: stop before the rear pod
  p.risers[0] = p.risers[1];
  EXPECT_NEAR(a.Update(p).vx_max_mps, StopSpeed(1.05), 1e-12);
}

// The margin rides on the estimate's body pitch, which moves while the rover stands
// before the riser: once judged, the riser stays one the pod cannot climb until its
// margin clears 1 by the hysteresis (0.10), and an edge lower than the axle never is.
TEST(SpeedAssist, ARiserJudgedUnclimbableStaysSoUntilItsMarginClearsTheHysteresis) {
  SpeedAssist a;
  Prediction p = Flat();
  p.n_risers = 1;
  RiserAhead& r = p.risers[0];
  r.pod = 2;
  r.x_m = 3.0;
  r.distance_m = 0.05;
  r.known_at_contact = true;
  r.climb.eq11_valid = true;
  r.climb.margin = 0.95;
  r.climb.climbable = false;
  EXPECT_EQ(a.Update(p).vx_max_mps, 0.0);
  r.climb.margin = 1.05;
  r.climb.climbable = true;
  EXPECT_EQ(a.Update(p).vx_max_mps, 0.0) << "a flicker above 1 does not drive it on";
  r.climb.margin = 1.12;
  EXPECT_TRUE(std::isinf(a.Update(p).vx_max_mps));
  r.climb.margin = 1.05;  // once cleared, a margin above 1 is climbable again
  EXPECT_TRUE(std::isinf(a.Update(p).vx_max_mps));
  r.climb.margin = 0.66;  // an edge: climbable whatever the margin (the predictor says so)
  r.climb.eq11_valid = false;
  r.climb.climbable = true;
  EXPECT_TRUE(std::isinf(a.Update(p).vx_max_mps));
}

TEST(SpeedAssist, LowStabilitySlowsWithHysteresisAndCriticalStabilityStops) {
  SpeedAssist a;
  const double slow = a.Update(Flat(0.375)).vx_max_mps;  // halfway between critical and warn
  EXPECT_NEAR(slow, 0.05 + 0.5 * 0.95, 1e-12);
  // Within the hysteresis the slow-down still names itself (no flapping mode), then ends.
  EXPECT_EQ(std::string(a.Update(Flat(0.52)).reason),
            "speed assistance: slowing for low tip-over stability ahead");
  EXPECT_TRUE(std::isinf(a.Update(Flat(0.56)).vx_max_mps));
  // Critical stability ahead: slow to the least speed, and stand still a margin short of it.
  Prediction p = Flat();
  p.samples[8].stability = 0.2;  // 0.40 m ahead
  EXPECT_NEAR(a.Update(p).vx_max_mps, 0.05, 1e-12);
  p.samples[8].stability = 1.0;
  p.samples[2].stability = 0.2;  // 0.10 m ahead: within the margin
  EXPECT_EQ(a.Update(p).vx_max_mps, 0.0);
  EXPECT_EQ(std::string(a.limit().reason), "speed assistance: stopping before critical tip-over stability");
  // Beyond the body's known ground nothing is judged.
  Prediction far = Flat();
  far.samples[20].stability = 0.0;
  EXPECT_TRUE(std::isinf(a.Update(far).vx_max_mps));
}

}  // namespace
}  // namespace rover::assist
