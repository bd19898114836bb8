#include "rover/sim/terrain.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <string>
#include "rover/common/units.hpp"

namespace rover::sim {
namespace {

TEST(sim_TerrainParser, BuiltinsParse) {
  for (const std::string& name : BuiltinCourseNames()) {
    const Result<TerrainCourse> r = BuiltinCourse(name);
    ASSERT_TRUE(r.ok()) << name << ": " << r.status().ToString();
    EXPECT_EQ(r->name, name);
    EXPECT_GT(r->LengthM(), 5.0);
  }
  const Result<TerrainCourse> moon = BuiltinCourse("moon");
  ASSERT_FALSE(moon.ok());
  EXPECT_EQ(moon.status().code(), StatusCode::kNotFound);
  EXPECT_NE(moon.status().message().find("'moon'"), std::string::npos);
}

TEST(sim_TerrainParser, StairsGeometryMatchesIssue) {
  const Result<TerrainCourse> r = BuiltinCourse("stairs");
  ASSERT_TRUE(r.ok());
  const auto& left = r->left;
  // flat 2.5 m, then five 0.17 m rises with 0.28 m treads.
  EXPECT_DOUBLE_EQ(TerrainCourse::HeightAt(left, 2.49), 0.0);
  EXPECT_NEAR(TerrainCourse::HeightAt(left, 2.5 + 0.01), 0.17, 1e-12);
  EXPECT_NEAR(TerrainCourse::HeightAt(left, 2.5 + 4 * 0.28 + 0.01), 0.85, 1e-12);
  EXPECT_NEAR(TerrainCourse::HeightAt(left, 20.0), 0.85, 1e-12);
}

TEST(sim_TerrainParser, RampAndSideHeights) {
  const Result<TerrainCourse> r =
      ParseTerrain("name t\nramp 2 15\nside left 0.1 2 0.5 # plank\nsegment flat 1\n", "t.txt");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const double top = 2.0 * std::tan(rover::DegToRad(15.0));
  EXPECT_NEAR(TerrainCourse::HeightAt(r->left, 1.0), 0.5 * top, 1e-12);
  EXPECT_NEAR(TerrainCourse::HeightAt(r->left, 3.0), top + 0.1, 1e-12);
  EXPECT_NEAR(TerrainCourse::HeightAt(r->right, 3.0), top, 1e-12);
  EXPECT_NEAR(TerrainCourse::HeightAt(r->left, 4.5), top, 1e-12);
}

TEST(sim_TerrainParser, RoughIsSeeded) {
  const auto a = ParseTerrain("rough 3 0.05 0.8 5\n");
  const auto b = ParseTerrain("rough 3 0.05 0.8 5\n");
  const auto c = ParseTerrain("rough 4 0.05 0.8 5\n");
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_DOUBLE_EQ(TerrainCourse::HeightAt(a->left, 2.3), TerrainCourse::HeightAt(b->left, 2.3));
  EXPECT_NE(TerrainCourse::HeightAt(a->left, 2.3), TerrainCourse::HeightAt(c->left, 2.3));
  // Amplitude bound: a sum of sinusoids with weights summing to 1.
  for (double x = 0.0; x < 5.0; x += 0.01) {
    EXPECT_LE(std::abs(TerrainCourse::HeightAt(a->left, x)), 0.05 + 1e-12);
  }
}

struct BadInput {
  const char* text;
  int line;
  const char* message;  // expected substring
};

TEST(sim_TerrainParser, MalformedInputsGiveLineNumberedErrors) {
  const BadInput cases[] = {
      {"name a\nflat 2\n\n# c\nflat 1\nflat 1\nstep -2\n", 7,
       "terrain.txt:7: expected a positive step height, got '-2'"},
      {"flat\n", 1, "terrain.txt:1: expected 'flat <length_m>', got 0 arguments"},
      {"flat 1\nflat abc\n", 2, "terrain.txt:2: expected a positive flat length, got 'abc'"},
      {"ramp 2 75\n", 1, "expected a ramp angle in (-60, 60) deg, got '75'"},
      {"ramp 2 60\n", 1, "expected a ramp angle"},
      {"flat 1\nbogus 3\n", 2, "terrain.txt:2: unknown directive 'bogus'"},
      {"stairs 0 0.17 0.28\n", 1, "expected a number of stairs"},
      {"stairs 2.5 0.17 0.28\n", 1, "expected a number of stairs"},
      {"side middle 0.1 2\n", 1, "expected 'left' or 'right', got 'middle'"},
      {"side left 0.1 2 1.5\n", 1, "side ramp length"},
      {"rough -1 0.05 0.8 5\n", 1, "expected a seed"},
      {"rough 1 0.05 0.01 5\n", 1, "rough wavelength"},
      {"flat 150\nflat 60\n", 2, "course longer than 200 m"},
      {"flat nan\n", 1, "positive flat length, got 'nan'"},
      {"flat 1e999\n", 1, "positive flat length"},
      {"step 1 2\n", 1, "expected 'step <height_m>', got 2 arguments"},
      {"segment\n", 1, "expected 'segment <kind> ...'"},
      {"name\n", 1, "expected 'name <identifier>'"},
  };
  for (const BadInput& c : cases) {
    const Result<TerrainCourse> r = ParseTerrain(c.text, "terrain.txt");
    ASSERT_FALSE(r.ok()) << c.text;
    const std::string& message = r.status().message();
    EXPECT_EQ(r.status().code(), StatusCode::kParseError) << c.text;
    // "<source>:<line>: <what>"
    EXPECT_EQ(message.rfind("terrain.txt:" + std::to_string(c.line) + ": ", 0), 0u)
        << c.text << " -> " << message;
    EXPECT_NE(message.find(c.message), std::string::npos) << c.text << " -> " << message;
  }
}

TEST(sim_TerrainParser, CommentsBlankLinesAndCrlfAreAccepted) {
  const Result<TerrainCourse> r = ParseTerrain("# hi\r\n\r\n  name  x  # n\r\nflat 2\r\nstep 0.1\r\n");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->name, "x");
  EXPECT_NEAR(TerrainCourse::HeightAt(r->left, 2.5), 0.1, 1e-12);
}

TEST(sim_TerrainParser, RandomGarbageNeverCrashes) {
  std::mt19937 rng(1234);
  const std::string alphabet = "flatrmpsideghou 0123456789.-+e#\n\t\r\x01\xff";
  for (int i = 0; i < 2000; ++i) {
    std::string s;
    const auto len = rng() % 200;
    for (unsigned k = 0; k < len; ++k) s.push_back(alphabet[rng() % alphabet.size()]);
    const Result<TerrainCourse> r = ParseTerrain(s, "fuzz");
    if (!r.ok()) {
      const std::string& message = r.status().message();
      EXPECT_EQ(r.status().code(), StatusCode::kParseError) << message;
      ASSERT_EQ(message.rfind("fuzz:", 0), 0u) << message;
      // A 1-based line number follows the source name.
      EXPECT_GT(std::atoi(message.c_str() + 5), 0) << message;
    }
  }
}

TEST(sim_TerrainParser, MissingFileIsAnError) {
  const Result<TerrainCourse> r = LoadTerrainFile("/nonexistent/terrain.txt");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(r.status().message(), "/nonexistent/terrain.txt: missing (No such file or directory)");
}

}  // namespace
}  // namespace rover::sim
