#include "rover/operator/config.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "rover/testing/status.hpp"

namespace rover::op {
namespace {

// Writes text to a per-test temporary file and returns its path.
std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/operator_config_" + name + ".toml";
  std::ofstream(path) << text;
  return path;
}

// The message of a failed load or validation, "" when it succeeded.
std::string Error(const Status& status) { return status.ok() ? "" : status.message(); }
using rover::testing::FailsWith;

TEST(OperatorConfig, CommittedFileLoadsAndEqualsTheDefaults) {
  OperatorConfig config;
  std::string error;
  ASSERT_EQ(Error(LoadOperatorConfigFile(ROVER_SOURCE_DIR "/config/operator.toml", &config)), "");
  const OperatorConfig d;
  EXPECT_EQ(config.vehicle_id, d.vehicle_id);
  EXPECT_EQ(config.operator_id, d.operator_id);
  EXPECT_DOUBLE_EQ(config.command_rate_hz, d.command_rate_hz);
  EXPECT_DOUBLE_EQ(config.link.lost_timeout_s, d.link.lost_timeout_s);
  EXPECT_DOUBLE_EQ(config.estop.heartbeat_period_s, d.estop.heartbeat_period_s);
  EXPECT_EQ(config.dashboard.output_dir, d.dashboard.output_dir);
  EXPECT_DOUBLE_EQ(config.dashboard.snapshot_period_s, d.dashboard.snapshot_period_s);
  EXPECT_DOUBLE_EQ(config.dashboard.video_fps, d.dashboard.video_fps);
  EXPECT_EQ(config.dashboard.jpeg_quality, d.dashboard.jpeg_quality);
  EXPECT_DOUBLE_EQ(config.mission.wait_for_vehicle_s, d.mission.wait_for_vehicle_s);
  EXPECT_DOUBLE_EQ(config.keyboard.key_timeout_s, d.keyboard.key_timeout_s);
  EXPECT_EQ(config.joystick.vx.axis, d.joystick.vx.axis);
  EXPECT_DOUBLE_EQ(config.joystick.vx.scale, d.joystick.vx.scale);
  EXPECT_EQ(config.joystick.deadman_button, d.joystick.deadman_button);
  EXPECT_EQ(Error(ValidateOperatorConfig(config)), "");
}

TEST(OperatorConfig, ValuesOverrideDefaults) {
  const auto path = WriteTemp("override",
                              "vehicle_id = \"rover7\"\n[command]\nrate_hz = 20\n"
                              "[dashboard]\nsnapshot_period_s = 0\njpeg_quality = 95\n"
                              "[joystick]\nwz = { axis = 3, scale = 0.8 }\n");
  OperatorConfig config;
  std::string error;
  ASSERT_EQ(Error(LoadOperatorConfigFile(path, &config)), "");
  EXPECT_EQ(config.vehicle_id, "rover7");
  EXPECT_DOUBLE_EQ(config.command_rate_hz, 20.0);
  EXPECT_DOUBLE_EQ(config.dashboard.snapshot_period_s, 0.0);
  EXPECT_EQ(config.dashboard.jpeg_quality, 95);
  EXPECT_EQ(config.joystick.wz.axis, 3);
  EXPECT_DOUBLE_EQ(config.joystick.wz.scale, 0.8);
  EXPECT_EQ(config.joystick.vx.axis, 1);  // untouched keys keep their defaults
}

struct BadCase {
  const char* name;
  const char* text;
  const char* expected;  // substring of the error
  StatusCode code = StatusCode::kInvalidArgument;
};

// Test names and failure messages show the case name, not the struct's bytes.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class OperatorConfigErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(OperatorConfigErrors, NameTheProblemAndLeaveTheConfigUnchanged) {
  const auto& c = GetParam();
  const auto path = WriteTemp(c.name, c.text);
  OperatorConfig config;
  config.vehicle_id = "before";
  const Status status = LoadOperatorConfigFile(path, &config);
  EXPECT_TRUE(FailsWith(status, c.code, c.expected));
  EXPECT_TRUE(FailsWith(status, c.code, path)) << "the error names the file";
  EXPECT_EQ(config.vehicle_id, "before");
}

INSTANTIATE_TEST_SUITE_P(
    Cases, OperatorConfigErrors,
    ::testing::Values(
        BadCase{"unknown_top", "vehicle_id = \"a\"\nspeed = 3\n", "unknown key 'speed'"},
        BadCase{"unknown_nested", "[link]\nlost_timeout = 0.5\n", "unknown key 'link.lost_timeout'"},
        BadCase{"range", "[command]\nrate_hz = 0\n", "command.rate_hz: must be in [1, 1000]"},
        BadCase{"type", "[dashboard]\noutput_dir = 3\n", "dashboard.output_dir: expected a string"},
        BadCase{"int_type", "[dashboard]\njpeg_quality = 80.5\n", "expected an integer"},
        BadCase{"section_not_table", "link = 3\n", "link: expected a table"},
        BadCase{"axis_not_table", "[joystick]\nvx = 1\n", "joystick.vx: expected a table"},
        BadCase{"syntax", "vehicle_id = \n", ":1:", StatusCode::kParseError},
        BadCase{"nan", "[link]\nlost_timeout_s = nan\n", "link.lost_timeout_s: must be in"}),
    [](const ::testing::TestParamInfo<BadCase>& param_info) { return std::string(param_info.param.name); });

TEST(OperatorConfig, MissingFileIsAnError) {
  OperatorConfig config;
  EXPECT_TRUE(FailsWith(LoadOperatorConfigFile("/nonexistent/operator.toml", &config), StatusCode::kNotFound,
                        "/nonexistent/operator.toml"));
}

TEST(OperatorConfig, ValidationRejectsInconsistentValues) {
  OperatorConfig c;
  c.vehicle_id.clear();
  EXPECT_TRUE(FailsWith(ValidateOperatorConfig(c), StatusCode::kInvalidArgument, "vehicle_id"));
  c = OperatorConfig{};
  c.keyboard.linear_speed_mps = 3.0;  // above max_linear_speed_mps = 2
  EXPECT_TRUE(FailsWith(ValidateOperatorConfig(c), StatusCode::kInvalidArgument, "linear_speed_mps"));
  c = OperatorConfig{};
  c.joystick.estop_button = c.joystick.deadman_button;
  EXPECT_TRUE(FailsWith(ValidateOperatorConfig(c), StatusCode::kInvalidArgument, "buttons must differ"));
}

}  // namespace
}  // namespace rover::op
