// Geometry from the [geometry] TOML table: good values, bad values with clear errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "rover/model/config.hpp"

namespace rover::model {
namespace {

toml::table Parse(const char* text) { return toml::parse(text); }

TEST(GeometryConfig, ReadsValuesAndKeepsDefaultsForMissingKeys) {
  const toml::table t = Parse(R"(
wheel_radius_m = 0.25
friction_mu = 0.7
p_OC0_B = [0.0, 0.0, 0.1]
[front]
p_OJ_B = [0.1, 0, -0.02]
mass_kg = 55
)");
  Geometry g;
  const Status status = LoadGeometryFromToml(t, &g);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_DOUBLE_EQ(g.wheel_radius_m, 0.25);
  EXPECT_DOUBLE_EQ(g.friction_mu, 0.7);
  EXPECT_DOUBLE_EQ(g.p_OC0_B.z(), 0.1);
  EXPECT_DOUBLE_EQ(g.front.p_OJ_B.x(), 0.1);
  EXPECT_DOUBLE_EQ(g.front.mass_kg, 55.0);  // integer accepted as a number
  EXPECT_DOUBLE_EQ(g.half_track_m, 0.30);   // default kept
  EXPECT_DOUBLE_EQ(g.rear.p_JC_P.x(), -0.55);
}

struct BadCase {
  const char* toml;
  const char* expected_error_part;
};

TEST(GeometryConfig, BadValuesGiveClearErrorsAndLeaveGeometryUnchanged) {
  const BadCase cases[] = {
      {"wheel_radius_m = -0.1", "geometry.wheel_radius_m: must be finite and > 0, got -0.1"},
      {"half_track_m = \"wide\"", "geometry.half_track_m: expected a number"},
      {"friction_mu = 0.0", "geometry.friction_mu: must be finite and > 0"},
      {"wheel_radius_m = nan", "geometry.wheel_radius_m: must be finite"},
      {"p_OC0_B = [0.0, 0.1]", "geometry.p_OC0_B: expected an array of 3 numbers"},
      {"[rear]\np_JC_P = [0.0, true, 0.1]", "geometry.rear.p_JC_P[1]: expected a finite number"},
      {"[front]\nmass_kg = -5", "geometry.front.mass_kg: must be finite and >= 0"},
      {"wheel_radius = 0.3", "unknown key 'geometry.wheel_radius'"},
      {"front = 3", "geometry.front: expected a table"},
  };
  for (const BadCase& bad : cases) {
    Geometry g;
    g.wheel_radius_m = 0.3;
    const Status status = LoadGeometryFromToml(Parse(bad.toml), &g);
    EXPECT_EQ(status.code(), StatusCode::kInvalidArgument) << bad.toml;
    const std::string& error = status.message();
    EXPECT_NE(error.find(bad.expected_error_part), std::string::npos) << "error was: " << error;
    EXPECT_DOUBLE_EQ(g.wheel_radius_m, 0.3);
    EXPECT_DOUBLE_EQ(g.front.mass_kg, 50.0);
  }
}

TEST(GeometryConfig, FileLoaderReportsPathAndSyntaxErrors) {
  const std::string path = ::testing::TempDir() + "model_config_test.toml";
  {
    std::ofstream f(path);
    f << "[vehicle]\nrate_hz = 100\n[geometry]\nhalf_track_m = 0.35\n";
  }
  Geometry g;
  Status status = LoadGeometryFromTomlFile(path, &g);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_DOUBLE_EQ(g.half_track_m, 0.35);
  {
    std::ofstream f(path);
    f << "[geometry]\nhalf_track_m = = 0.35\n";
  }
  status = LoadGeometryFromTomlFile(path, &g);
  EXPECT_EQ(status.code(), StatusCode::kParseError);
  EXPECT_EQ(status.message().rfind(path + ":2:", 0), 0u) << status.message();  // file:line:col
  status = LoadGeometryFromTomlFile(path + ".missing", &g);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find(".missing"), std::string::npos) << status.message();
  std::remove(path.c_str());
}

}  // namespace
}  // namespace rover::model
