// The emulated link's profiles: the named figures, the overrides, the validation that
// makes a bad flag a usage error, and the token bucket that follows from a profile.
#include "link_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace rover::link {
namespace {

TEST(LinkProfile, NamedProfilesHaveTheDocumentedFigures) {
  const auto wifi = NamedProfile("wifi");
  ASSERT_TRUE(wifi);
  EXPECT_DOUBLE_EQ(wifi->rate_kbit, 2000.0);
  EXPECT_DOUBLE_EQ(wifi->delay_ms, 20.0);
  EXPECT_DOUBLE_EQ(wifi->loss, 0.01);
  EXPECT_FALSE(wifi->cut);
  const auto radio = NamedProfile("radio");
  ASSERT_TRUE(radio);
  EXPECT_DOUBLE_EQ(radio->rate_kbit, 500.0);
  EXPECT_DOUBLE_EQ(radio->delay_ms, 150.0);
  EXPECT_DOUBLE_EQ(radio->jitter_ms, 30.0);
  EXPECT_DOUBLE_EQ(radio->loss, 0.05);
  EXPECT_FALSE(radio->cut);
  const auto cut = NamedProfile("cut");
  ASSERT_TRUE(cut);
  EXPECT_DOUBLE_EQ(cut->rate_kbit, radio->rate_kbit) << "the radio's figures";
  EXPECT_DOUBLE_EQ(cut->delay_ms, radio->delay_ms);
  ASSERT_TRUE(cut->cut);
  EXPECT_DOUBLE_EQ(cut->cut->after_s, 0.0);
  EXPECT_DOUBLE_EQ(cut->cut->for_s, 5.0);
  EXPECT_FALSE(NamedProfile("lte"));
  for (const std::string& name : ProfileNames()) {
    ASSERT_TRUE(NamedProfile(name)) << name;
    EXPECT_TRUE(ValidateProfile(*NamedProfile(name)).ok()) << name;
  }
}

TEST(LinkProfile, EachFlagOverridesItsFigureOnly) {
  ProfileOverrides o;
  o.delay_ms = 40.0;
  o.loss = 0.0;
  const auto p = MakeProfile("radio", o);
  ASSERT_TRUE(p.ok()) << p.status().message();
  EXPECT_DOUBLE_EQ(p->delay_ms, 40.0);
  EXPECT_DOUBLE_EQ(p->loss, 0.0);
  EXPECT_DOUBLE_EQ(p->rate_kbit, 500.0);
  EXPECT_DOUBLE_EQ(p->jitter_ms, 30.0);
  EXPECT_FALSE(p->cut);
}

TEST(LinkProfile, ACutFlagSchedulesACutOnAnyProfile) {
  ProfileOverrides o;
  o.cut_for_s = 2.0;
  const auto wifi = MakeProfile("wifi", o);
  ASSERT_TRUE(wifi.ok());
  ASSERT_TRUE(wifi->cut);
  EXPECT_DOUBLE_EQ(wifi->cut->after_s, 0.0);
  EXPECT_DOUBLE_EQ(wifi->cut->for_s, 2.0);
  ProfileOverrides after;
  after.cut_after_s = 3.0;
  const auto cut = MakeProfile("cut", after);
  ASSERT_TRUE(cut.ok());
  EXPECT_DOUBLE_EQ(cut->cut->after_s, 3.0);
  EXPECT_DOUBLE_EQ(cut->cut->for_s, 5.0) << "the profile's default length";
}

TEST(LinkProfile, OutOfRangeFiguresAreInvalidNamingTheFlag) {
  struct Case {
    ProfileOverrides o;
    std::string flag;
  };
  const auto with = [](std::optional<double> ProfileOverrides::*figure, double value) {
    ProfileOverrides o;
    o.*figure = value;
    return o;
  };
  const std::vector<Case> cases = {
      {with(&ProfileOverrides::loss, 2.0), "--loss 2: the loss is a probability in [0, 1]"},
      {with(&ProfileOverrides::loss, -0.1), "--loss"},
      {with(&ProfileOverrides::rate_kbit, 0.0), "--rate-kbit"},
      {with(&ProfileOverrides::delay_ms, -1.0), "--delay-ms"},
      {with(&ProfileOverrides::jitter_ms, 200.0), "--jitter-ms"},  // more than the delay
      {with(&ProfileOverrides::cut_after_s, -1.0), "--cut-after"},
      {with(&ProfileOverrides::cut_for_s, 0.0), "--cut-for"},
      {with(&ProfileOverrides::rate_kbit, std::nan("")), "--rate-kbit"},
  };
  for (const Case& c : cases) {
    const auto p = MakeProfile("radio", c.o);
    ASSERT_FALSE(p.ok()) << c.flag;
    EXPECT_EQ(p.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(p.status().message().find(c.flag), std::string::npos) << p.status().message();
  }
  const auto unknown = MakeProfile("lte", {});
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().message(), "--profile lte: no such profile (wifi, radio, cut)");
}

TEST(LinkProfile, TheQueueHoldsTheDelayWorthOfBytesAndAtLeastFourFrames) {
  const auto radio = NamedProfile("radio");
  const TbfSettings r = TbfFor(*radio, 1500);
  EXPECT_EQ(r.rate_bit_s, 500000u);
  EXPECT_EQ(r.burst_bytes, 2u * 1514u);
  EXPECT_EQ(r.limit_bytes, 9375u) << "500 kbit/s for 150 ms";
  const TbfSettings w = TbfFor(*NamedProfile("wifi"), 1500);
  EXPECT_EQ(w.rate_bit_s, 2000000u);
  EXPECT_EQ(w.limit_bytes, 4u * 1514u) << "20 ms at 2 Mbit/s is 5000 bytes, under four frames";
}

TEST(LinkProfile, DescribeReadsLikeTheDocsTable) {
  EXPECT_EQ(Describe(*NamedProfile("radio")), "500 kbit/s, 150 ms ± 30 ms, 5 % loss");
  EXPECT_EQ(Describe(*NamedProfile("wifi")), "2000 kbit/s, 20 ms, 1 % loss");
  EXPECT_EQ(Describe(*NamedProfile("cut")), "500 kbit/s, 150 ms ± 30 ms, 5 % loss, cut for 5 s after 0 s");
}

}  // namespace
}  // namespace rover::link
