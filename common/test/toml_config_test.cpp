#include "rover/common/toml_config.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

namespace rover::config {
namespace {

TEST(TomlConfig, ReadsTypedValuesWithRangeChecksNamingTheKey) {
  const toml::table t = toml::parse("rate_hz = 100\nratio = 0.5\nname = 'x'\nflag = true\n");
  double rate = 0, ratio = 0;
  std::string name, error;
  bool flag = false;
  long long n = 7;
  EXPECT_TRUE(ReadDouble(t, "loop", "rate_hz", 1, 1000, &rate, &error));
  EXPECT_EQ(rate, 100.0);  // integers are accepted as numbers
  EXPECT_TRUE(ReadDouble(t, "loop", "ratio", 0, 1, &ratio, &error));
  EXPECT_TRUE(ReadString(t, "", "name", &name, &error));
  EXPECT_TRUE(ReadBool(t, "", "flag", &flag, &error));
  EXPECT_TRUE(ReadInt(t, "", "missing", 0, 10, &n, &error));
  EXPECT_EQ(n, 7);  // absent keys keep their value
  EXPECT_FALSE(ReadDouble(t, "loop", "rate_hz", 1, 50, &rate, &error));
  EXPECT_EQ(error, "loop.rate_hz: must be in [1, 50], got 100");
  EXPECT_FALSE(ReadBool(t, "", "name", &flag, &error));
  EXPECT_EQ(error, "name: expected true or false");
}

TEST(TomlConfig, UnknownKeysAreErrors) {
  const toml::table t = toml::parse("rate_hz = 100\nrate_hzz = 3\n");
  std::string error;
  EXPECT_FALSE(CheckKnownKeys(t, "loop", {"rate_hz"}, &error));
  EXPECT_EQ(error, "unknown key 'loop.rate_hzz' (known: rate_hz)");
}

TEST(TomlConfig, SyntaxErrorsCarryFileLineAndColumn) {
  const std::string path = ::testing::TempDir() + "bad_config.toml";
  std::ofstream(path) << "a = 1\nb = = 2\n";
  toml::table t;
  std::string error;
  EXPECT_FALSE(ParseFile(path, &t, &error));
  EXPECT_EQ(error.rfind(path + ":2:", 0), 0u) << error;
  EXPECT_FALSE(ParseFile("/nonexistent/x.toml", &t, &error));
  EXPECT_NE(error.find("/nonexistent/x.toml"), std::string::npos);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace rover::config
