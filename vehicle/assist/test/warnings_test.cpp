// The warning line: what it says, its level, and each event once.
#include "rover/assist/warnings.hpp"

#include <gtest/gtest.h>

#include <string>

namespace rover::assist {
namespace {

Prediction WithRiser(int pod, double height_m, double time_s, double margin, double x_m = 2.0) {
  Prediction p;
  p.valid = true;
  p.n_risers = 1;
  RiserAhead& r = p.risers[0];
  r.pod = pod;
  r.height_m = height_m;
  r.time_s = time_s;
  r.distance_m = 0.3 * time_s;
  r.x_m = x_m;
  r.climb.margin = margin;
  r.climb.climbable = margin >= 1.0;
  r.placed = true;
  r.known_at_contact = true;
  return p;
}

TEST(Warnings, ARiserIsAnnouncedOnceWithItsPodHeightTimeAndMargin) {
  WarningTracker w;
  const Warning& a = w.Update(WithRiser(2, 0.40, 1.2, 1.3));
  EXPECT_EQ(std::string(a.text.data()), "rear pod meets a 0.40 m riser in 1.2 s: climb margin 1.30");
  EXPECT_EQ(a.level, WarningLevel::kWarn);
  EXPECT_TRUE(a.new_event);
  // The same riser a little later: the same event, not logged again.
  const Warning& b = w.Update(WithRiser(2, 0.40, 1.0, 1.3, 2.02));
  EXPECT_FALSE(b.new_event);
  EXPECT_TRUE(w.Update(WithRiser(0, 0.40, 1.0, 1.3, 2.02)).new_event);  // another pod
  // Found one the pod cannot climb once nearer: that is news, logged once more.
  const Warning& c = w.Update(WithRiser(2, 0.40, 0.8, 0.9, 2.03));
  EXPECT_EQ(c.level, WarningLevel::kCritical);
  EXPECT_TRUE(c.new_event);
  EXPECT_FALSE(w.Update(WithRiser(2, 0.40, 0.7, 0.9, 2.03)).new_event);
}

TEST(Warnings, ARiserThePodCannotClimbIsCriticalAndADropIsNamedAsSuch) {
  WarningTracker w;
  const Warning& a = w.Update(WithRiser(0, 0.60, 2.0, 0.8));
  EXPECT_EQ(a.level, WarningLevel::kCritical);
  EXPECT_NE(std::string(a.text.data()).find("(cannot climb)"), std::string::npos);
  const Warning& d = w.Update(WithRiser(2, -0.15, 3.0, 10.0, 4.0));
  EXPECT_EQ(std::string(d.text.data()), "rear pod meets a 0.15 m drop in 3.0 s");
}

TEST(Warnings, ARiserWhoseContactIsNotOnTracedGroundClaimsNoMargin) {
  WarningTracker w;
  Prediction p = WithRiser(0, 0.11, 1.5, 0.0);
  p.risers[0].known_at_contact = false;  // the front pod still on it
  p.risers[0].complete = false;
  const Warning& a = w.Update(p);
  EXPECT_EQ(a.level, WarningLevel::kWarn);
  EXPECT_EQ(std::string(a.text.data()), "central pod meets a >= 0.11 m riser in 1.5 s");
}

TEST(Warnings, LowStabilityOutranksAnAnnouncedRiserAndNothingValidSaysNothing) {
  WarningTracker w;
  Prediction p = WithRiser(2, 0.40, 1.2, 1.3);
  p.min_stability = 0.2;
  p.min_stability_distance_m = 1.1;
  const Warning& a = w.Update(p);
  EXPECT_EQ(a.level, WarningLevel::kCritical);
  EXPECT_EQ(std::string(a.text.data()), "tip-over margin 0.20 1.1 m ahead: near tipping");
  EXPECT_TRUE(a.new_event);
  EXPECT_FALSE(w.Update(p).new_event);
  p.valid = false;
  EXPECT_EQ(w.Update(p).level, WarningLevel::kNone);
  EXPECT_EQ(std::string(w.warning().text.data()), "");
}

}  // namespace
}  // namespace rover::assist
