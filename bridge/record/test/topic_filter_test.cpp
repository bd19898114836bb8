#include "rover/record/topic_filter.hpp"

#include <gtest/gtest.h>

namespace rover::record {
namespace {

TEST(WildcardMatch, StarMatchesAnyRunIncludingSlashes) {
  EXPECT_TRUE(WildcardMatch("rt/rover/*", "rt/rover/state"));
  EXPECT_TRUE(WildcardMatch("rt/rover/*", "rt/rover/dashboard/compressed"));
  EXPECT_TRUE(WildcardMatch("*", ""));
  EXPECT_TRUE(WildcardMatch("*state", "rt/rover/state"));
  EXPECT_TRUE(WildcardMatch("rt/*/st*e", "rt/rover/state"));
  EXPECT_FALSE(WildcardMatch("rt/rover/*", "rt/cmd_vel"));
  EXPECT_FALSE(WildcardMatch("rt/rover/state", "rt/rover/states"));
}

TEST(WildcardMatch, QuestionMarkIsExactlyOneCharacter) {
  EXPECT_TRUE(WildcardMatch("rt/rover/stat?", "rt/rover/state"));
  EXPECT_FALSE(WildcardMatch("rt/rover/stat?", "rt/rover/stat"));
}

TEST(WildcardMatch, ManyStarsOnLongTextTerminate) {
  const std::string text(10000, 'a');
  EXPECT_FALSE(WildcardMatch("*a*a*a*a*a*a*b", text));
  EXPECT_TRUE(WildcardMatch("*a*a*a*a*a*a*", text));
}

TEST(TopicFilter, EmptyAllowAcceptsAllAndDenyWins) {
  EXPECT_TRUE(TopicFilter().Accepts("rt/anything"));
  const TopicFilter filter({"rt/rover/*"}, {"rt/rover/dashboard/*"});
  EXPECT_TRUE(filter.Accepts("rt/rover/state"));
  EXPECT_FALSE(filter.Accepts("rt/rover/dashboard/compressed"));
  EXPECT_FALSE(filter.Accepts("rt/cmd_vel"));
  const TopicFilter deny_only({}, {"*image*"});
  EXPECT_TRUE(deny_only.Accepts("rt/rover/state"));
  EXPECT_FALSE(deny_only.Accepts("rt/camera/image_raw"));
}

}  // namespace
}  // namespace rover::record
