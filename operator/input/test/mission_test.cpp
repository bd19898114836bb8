#include "rover/input/mission.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace rover::input {
namespace {

// The lines of a failed parse's message: one bad line of the script each.
std::vector<std::string> ErrorLines(const Result<Mission>& result) {
  std::vector<std::string> lines;
  std::istringstream in(result.status().message());
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// "line N: ..." -> N; 0 for a whole-script error (no prefix).
int LineOf(const std::string& error) {
  if (error.rfind("line ", 0) != 0) return 0;
  return std::atoi(error.c_str() + 5);
}

TEST(MissionParser, ParsesEveryKindWithCommentsAndBlankLines) {
  const auto result = ParseMission(
      "# climb the step\n"
      "\n"
      "1.0 hold\n"
      "4 vx=0.3\n"
      "2.5 vx=0.2 wz=-0.1   # gentle turn\n"
      "  0.5\testop\r\n"
      "0.5 clear_estop\n"
      "2 vz=+0.05 wy=0.1 vy=0 wx=0\n"
      "1\n");
  ASSERT_TRUE(result.ok()) << result.status().message();
  const auto& s = result->segments;
  ASSERT_EQ(s.size(), 7u);
  EXPECT_EQ(s[0].kind, SegmentKind::kHold);
  EXPECT_EQ(s[0].source_line, 3);
  EXPECT_EQ(s[1].kind, SegmentKind::kDrive);
  EXPECT_DOUBLE_EQ(s[1].twist[model::kVx], 0.3);
  EXPECT_DOUBLE_EQ(s[2].duration_s, 2.5);
  EXPECT_DOUBLE_EQ(s[2].twist[model::kWz], -0.1);
  EXPECT_EQ(s[3].kind, SegmentKind::kEstop);
  EXPECT_EQ(s[3].source_line, 6);
  EXPECT_EQ(s[4].kind, SegmentKind::kClearEstop);
  EXPECT_DOUBLE_EQ(s[5].twist[model::kVz], 0.05);
  EXPECT_DOUBLE_EQ(s[5].twist[model::kWy], 0.1);
  EXPECT_TRUE(s[6].twist.isExactlyZero());
  EXPECT_EQ(s[6].kind, SegmentKind::kDrive);
  EXPECT_DOUBLE_EQ(result->TotalDurationS(), 11.5);
}

struct BadCase {
  const char* text;
  int line;          // expected line of the (first) error
  const char* what;  // substring the message must contain
};

class MissionParserBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(MissionParserBadInput, ReportsTheLineAndReason) {
  const BadCase& c = GetParam();
  const auto result = ParseMission(c.text);
  ASSERT_FALSE(result.ok()) << c.text;
  EXPECT_EQ(result.status().code(), StatusCode::kParseError);
  const auto errors = ErrorLines(result);
  ASSERT_FALSE(errors.empty());
  EXPECT_EQ(LineOf(errors.front()), c.line) << result.status().message();
  EXPECT_NE(errors.front().find(c.what), std::string::npos) << "message: " << errors.front();
}

INSTANTIATE_TEST_SUITE_P(
    Cases, MissionParserBadInput,
    ::testing::Values(
        BadCase{"1 vx=0.1\nfoo vx=1\n", 2, "expected a duration"},
        BadCase{"vx=0.1 2\n", 1, "expected a duration"}, BadCase{"# c\n\n-1 vx=0.1\n", 3, ">= 0"},
        BadCase{"1 vx=0.1\n2 vq=0.1\n", 2, "unknown key 'vq'"}, BadCase{"1 vx=abc\n", 1, "finite number"},
        BadCase{"1 vx=\n", 1, "finite number"}, BadCase{"1 vx=0.1.2\n", 1, "finite number"},
        BadCase{"1 vx=nan\n", 1, "finite number"}, BadCase{"1 wz=inf\n", 1, "finite number"},
        BadCase{"1 vx=1e999\n", 1, "finite number"}, BadCase{"nan hold\n", 1, "finite"},
        BadCase{"inf vx=0.1\n", 1, "finite"}, BadCase{"1 vx=0.1 vx=0.2\n", 1, "given twice"},
        BadCase{"1 vx 0.1\n", 1, "key=value"},
        BadCase{"1 hold vx=0.1\n", 1, "unexpected 'vx=0.1' after 'hold'"},
        BadCase{"1 estop now\n", 1, "after 'estop'"}, BadCase{"1 VX=0.1\n", 1, "unknown key 'VX'"},
        BadCase{"1 vx=30\n", 1, "exceeds the limit"}, BadCase{"1 wz=-9\n", 1, "rad/s"},
        BadCase{"1e9 hold\n", 1, "exceeds the limit"}, BadCase{"1s vx=0.1\n", 1, "expected a duration"},
        BadCase{"1 vx=0.1\r\n\r\n3 vx=0,1\r\n", 3, "finite number"}, BadCase{"1 =0.1\n", 1, "unknown key ''"},
        BadCase{"1 vx=0.1\n2 hold\n\n\n5 drive\n", 5, "key=value"}, BadCase{"", 0, "no segments"},
        BadCase{"# only comments\n   \n\t\n", 0, "no segments"},
        BadCase{"0 hold\n0 estop\n", 0, "zero total duration"}));

TEST(MissionParser, CollectsEveryBadLineInOrder) {
  const auto result = ParseMission("1 vx=0.1\nbad\n2 hold\n3 vq=1\n4 vx=0.2\n5 vx=x\n");
  EXPECT_FALSE(result.ok());
  const auto errors = ErrorLines(result);
  ASSERT_EQ(errors.size(), 3u) << result.status().message();
  EXPECT_EQ(LineOf(errors[0]), 2);
  EXPECT_EQ(LineOf(errors[1]), 4);
  EXPECT_EQ(LineOf(errors[2]), 6);
  EXPECT_EQ(errors[1].rfind("line 4: ", 0), 0u);
}

TEST(MissionParser, ControlBytesAreQuotedNotEchoed) {
  const std::string text("1 v\x01\x1b[2J=1\n", 11);
  const auto result = ParseMission(text);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().message().find('\x1b'), std::string::npos);
  EXPECT_NE(result.status().message().find("\\x1b"), std::string::npos);
}

TEST(MissionParser, NulBytesAndLastLineWithoutNewline) {
  const std::string text("1 vx=0.1\n2 vx=0.2\0 wz=1", 23);
  const auto result = ParseMission(text);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(LineOf(ErrorLines(result).at(0)), 2);
  const auto ok = ParseMission("1 vx=0.1\n2 wz=0.5");
  ASSERT_TRUE(ok.ok());
  EXPECT_DOUBLE_EQ(ok->segments[1].twist[model::kWz], 0.5);
}

TEST(MissionParser, ErrorCountIsBounded) {
  std::string text;
  for (int i = 0; i < 1000; ++i) text += "bad\n";
  MissionParseOptions options;
  options.max_errors = 10;
  const auto result = ParseMission(text, options);
  EXPECT_EQ(ErrorLines(result).size(), 10u);
}

// Random bytes (fixed seed) must never crash, throw, or produce a mission
// with non-finite values; this is the "never crashes on any input" contract.
TEST(MissionParser, RandomBytesNeverCrash) {
  std::mt19937 rng(1234);
  const std::string alphabet = "0123456789.+-eE vxyzw=#\n\r\tholdestopclear_nanif";
  for (int trial = 0; trial < 2000; ++trial) {
    std::string text;
    const int n = static_cast<int>(rng() % 80);
    for (int i = 0; i < n; ++i) {
      if (rng() % 8 == 0) {
        text.push_back(static_cast<char>(rng() % 256));
      } else {
        text.push_back(alphabet[rng() % alphabet.size()]);
      }
    }
    const auto result = ParseMission(text);
    EXPECT_NE(result.ok(), !result.status().message().empty());
    if (result.ok()) {
      for (const auto& s : result->segments) {
        ASSERT_TRUE(std::isfinite(s.duration_s));
        ASSERT_TRUE(std::isfinite(s.twist[model::kVx]) && std::isfinite(s.twist[model::kWz]));
      }
    }
  }
}

Mission MustParse(const char* text) {
  auto result = ParseMission(text);
  EXPECT_TRUE(result.ok()) << result.status().message();
  return result.ok() ? std::move(result).value() : Mission{};
}

TEST(MissionPlayer, MapsElapsedTimeToSegments) {
  MissionPlayer player(MustParse("1 hold\n2 vx=0.3\n0.5 vx=0.1 wz=0.2\n"));
  EXPECT_DOUBLE_EQ(player.TotalDurationS(), 3.5);

  auto out = player.At(0.5);
  EXPECT_FALSE(out.command.enable);
  EXPECT_EQ(out.segment_index, 0u);

  out = player.At(1.0);  // boundaries belong to the segment that starts there
  EXPECT_TRUE(out.command.enable);
  EXPECT_DOUBLE_EQ(out.command.twist[model::kVx], 0.3);
  EXPECT_EQ(out.segment_index, 1u);

  out = player.At(2.999);
  EXPECT_EQ(out.segment_index, 1u);
  out = player.At(3.2);
  EXPECT_EQ(out.segment_index, 2u);
  EXPECT_DOUBLE_EQ(out.command.twist[model::kWz], 0.2);
  EXPECT_FALSE(out.finished);

  out = player.At(3.5);
  EXPECT_TRUE(out.finished);
  EXPECT_FALSE(out.command.enable);
  EXPECT_TRUE(out.command.twist.isExactlyZero());
  EXPECT_FALSE(out.segment_index.has_value());
  EXPECT_TRUE(player.Finished(3.5));
  EXPECT_FALSE(player.Finished(3.49));
}

TEST(MissionPlayer, BeforeStartAndNonFiniteTimeAreDisabled) {
  MissionPlayer player(MustParse("2 vx=0.3\n"));
  EXPECT_FALSE(player.At(-0.1).command.enable);
  EXPECT_FALSE(player.At(std::nan("")).command.enable);
  EXPECT_FALSE(player.At(std::nan("")).finished);
}

TEST(MissionPlayer, EstopActionsAreReportedOnceEvenForZeroLengthSegments) {
  MissionPlayer player(MustParse("1 vx=0.2\n0 estop\n1 hold\n0 clear_estop\n1 vx=0.1\n"));
  auto out = player.Update(0.0);
  EXPECT_TRUE(out.estop_actions.empty());
  out = player.Update(0.98);
  EXPECT_TRUE(out.estop_actions.empty());
  out = player.Update(1.02);  // crossed the zero-length estop at t = 1
  ASSERT_EQ(out.estop_actions.size(), 1u);
  EXPECT_EQ(out.estop_actions[0], EstopAction::kEngage);
  EXPECT_FALSE(out.command.enable);  // in the hold
  EXPECT_EQ(out.segment_index, 2u);
  out = player.Update(1.5);
  EXPECT_TRUE(out.estop_actions.empty());
  // One big step over both the clear and the next drive start.
  out = player.Update(2.5);
  ASSERT_EQ(out.estop_actions.size(), 1u);
  EXPECT_EQ(out.estop_actions[0], EstopAction::kClear);
  EXPECT_TRUE(out.command.enable);
  EXPECT_DOUBLE_EQ(out.command.twist[model::kVx], 0.1);
  // Time going backwards does not replay events.
  out = player.Update(0.5);
  EXPECT_TRUE(out.estop_actions.empty());
  out = player.Update(10.0);
  EXPECT_TRUE(out.finished);
  EXPECT_TRUE(out.estop_actions.empty());
}

TEST(MissionPlayer, EstopAndClearInOneUpdateKeepScriptOrder) {
  MissionPlayer player(MustParse("0.1 estop\n0.1 clear_estop\n1 vx=0.1\n"));
  const auto out = player.Update(0.5);
  ASSERT_EQ(out.estop_actions.size(), 2u);
  EXPECT_EQ(out.estop_actions[0], EstopAction::kEngage);
  EXPECT_EQ(out.estop_actions[1], EstopAction::kClear);
}

TEST(MissionPlayer, EmptyMissionIsFinishedAtOnce) {
  MissionPlayer player(Mission{});
  EXPECT_TRUE(player.At(0.0).finished);
  EXPECT_TRUE(player.Update(0.0).finished);
}

}  // namespace
}  // namespace rover::input
