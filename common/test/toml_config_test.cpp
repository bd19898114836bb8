#include "rover/common/toml_config.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

namespace rover::config {
namespace {

TEST(TomlConfig, ReadsTypedValuesWithRangeChecksNamingTheKey) {
  const toml::table t = toml::parse("rate_hz = 100\nratio = 0.5\nname = 'x'\nflag = true\n");
  double rate = 0, ratio = 0;
  std::string name;
  bool flag = false;
  long long n = 7;
  EXPECT_TRUE(ReadDouble(t, "loop", "rate_hz", 1, 1000, &rate).ok());
  EXPECT_EQ(rate, 100.0);  // integers are accepted as numbers
  EXPECT_TRUE(ReadDouble(t, "loop", "ratio", 0, 1, &ratio).ok());
  EXPECT_TRUE(ReadString(t, "", "name", &name).ok());
  EXPECT_TRUE(ReadBool(t, "", "flag", &flag).ok());
  EXPECT_TRUE(ReadInt(t, "", "missing", 0, 10, &n).ok());
  EXPECT_EQ(n, 7);  // absent keys keep their value
  const Status range = ReadDouble(t, "loop", "rate_hz", 1, 50, &rate);
  EXPECT_EQ(range.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(range.message(), "loop.rate_hz: must be in [1, 50], got 100");
  EXPECT_EQ(ReadBool(t, "", "name", &flag).message(), "name: expected true or false");
  EXPECT_EQ(ReadPositive(t, "loop", "name", &rate).message().rfind("loop.name: expected a number", 0), 0u);
}

TEST(TomlConfig, BoundsAndVectors) {
  const toml::table t = toml::parse(
      "neg = -0.1\nzero = 0\nv = [1, 2.5, 3]\nshort = [1, 2]\n"
      "bad = [1, true, 3]\n");
  double x = 7.0;
  EXPECT_EQ(ReadPositive(t, "g", "neg", &x).message(), "g.neg: must be finite and > 0, got -0.1");
  EXPECT_EQ(ReadPositive(t, "g", "zero", &x).message(), "g.zero: must be finite and > 0, got 0");
  EXPECT_TRUE(ReadNonNegative(t, "g", "zero", &x).ok());
  EXPECT_EQ(x, 0.0);
  EXPECT_EQ(ReadNonNegative(t, "g", "neg", &x).message(), "g.neg: must be finite and >= 0, got -0.1");
  std::array<double, 3> v{};
  ASSERT_TRUE(ReadVector3(t, "g", "v", &v).ok());
  EXPECT_EQ(v[1], 2.5);
  EXPECT_EQ(ReadVector3(t, "g", "short", &v).message().rfind("g.short: expected an array of 3 numbers", 0),
            0u);
  EXPECT_EQ(ReadVector3(t, "g", "bad", &v).message(), "g.bad[1]: expected a finite number, got true");
  EXPECT_EQ(v[1], 2.5);  // unchanged on an error
}

TEST(TomlConfig, FirstErrorAndAnnotate) {
  const Status bad(StatusCode::kInvalidArgument, "b: bad");
  EXPECT_TRUE(FirstError({Status::Ok(), Status::Ok()}).ok());
  EXPECT_EQ(FirstError({Status::Ok(), bad, Status(StatusCode::kNotFound, "c")}).message(), "b: bad");
  EXPECT_EQ(Annotate(bad, "f.toml").message(), "f.toml: b: bad");
  EXPECT_EQ(Annotate(bad, "f.toml").code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(Annotate(Status::Ok(), "f.toml").ok());
}

TEST(TomlConfig, UnknownKeysAreErrors) {
  const toml::table t = toml::parse("rate_hz = 100\nrate_hzz = 3\n");
  EXPECT_EQ(CheckKnownKeys(t, "loop", {"rate_hz"}).message(), "unknown key 'loop.rate_hzz' (known: rate_hz)");
}

TEST(TomlConfig, SyntaxErrorsCarryFileLineAndColumn) {
  const std::string path = ::testing::TempDir() + "bad_config.toml";
  std::ofstream(path) << "a = 1\nb = = 2\n";
  const auto bad = ParseFile(path);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kParseError);
  EXPECT_EQ(bad.status().message().rfind(path + ":2:", 0), 0u) << bad.status().message();
  const auto missing = ParseFile("/nonexistent/x.toml");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("/nonexistent/x.toml"), std::string::npos);
  std::ofstream(path) << "a = 1\n";
  const auto good = ParseFile(path);
  ASSERT_TRUE(good.ok()) << good.status().message();
  EXPECT_EQ((*good)["a"].value<int>(), 1);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace rover::config
