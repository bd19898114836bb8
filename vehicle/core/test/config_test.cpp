#include "rover/vehicle/config.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include "rover/common/units.hpp"
#include "rover/testing/status.hpp"

namespace rover::vehicle {
namespace {

// The message of a failed load or validation, "" when it succeeded.
std::string Error(const Status& status) { return status.ok() ? "" : status.message(); }

using rover::testing::FailsWith;

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(VehicleConfig, TheShippedConfigFileLoadsAndMatchesTheDefaults) {
  VehicleConfig config;
  ASSERT_EQ(Error(LoadVehicleConfigFile(std::string(ROVER_SOURCE_DIR) + "/config/vehicle.toml", &config)),
            "");
  const VehicleConfig defaults;
  EXPECT_EQ(config.vehicle_id, defaults.vehicle_id);
  EXPECT_EQ(config.loop_rate_hz, defaults.loop_rate_hz);
  EXPECT_EQ(config.control.cmd_timeout_s, defaults.control.cmd_timeout_s);
  EXPECT_EQ(config.control.limits.axes[model::kVx].max_abs, defaults.control.limits.axes[model::kVx].max_abs);
  EXPECT_EQ(config.geometry.wheel_radius_m, defaults.geometry.wheel_radius_m);
  EXPECT_EQ(config.warm_caches, defaults.warm_caches);
  EXPECT_EQ(config.loop_cpu, defaults.loop_cpu);
  EXPECT_EQ(config.wheel_shaper.wheel_accel_limit_radps2, defaults.wheel_shaper.wheel_accel_limit_radps2);
  EXPECT_EQ(config.wheel_shaper.singular_exit_b, defaults.wheel_shaper.singular_exit_b);
  EXPECT_EQ(config.inverse_b_damping, defaults.inverse_b_damping);
  EXPECT_DOUBLE_EQ(config.estimate_uncertain_enter_rad, defaults.estimate_uncertain_enter_rad);
  EXPECT_DOUBLE_EQ(config.estimate_uncertain_exit_rad, defaults.estimate_uncertain_exit_rad);
  EXPECT_EQ(config.control.uncertain_limit_scale, defaults.control.uncertain_limit_scale);
  EXPECT_EQ(Error(ValidateVehicleConfig(config)), "");
}

TEST(VehicleConfig, WheelCommandKeysLoadAndBadValuesNameTheKey) {
  VehicleConfig config;
  const auto good = Write("vehicle_wheels.toml",
                          "[command]\nwheel_accel_limit_radps2 = 20\ninverse_b_damping = 0.05\n"
                          "estimate_uncertain_enter_deg = 12\nestimate_uncertain_exit_deg = 6\n"
                          "estimate_uncertain_limit_scale = 0.5\n");
  ASSERT_EQ(Error(LoadVehicleConfigFile(good, &config)), "");
  EXPECT_EQ(config.wheel_shaper.wheel_accel_limit_radps2, 20.0);
  EXPECT_EQ(config.inverse_b_damping, 0.05);
  EXPECT_NEAR(config.estimate_uncertain_enter_rad, rover::DegToRad(12.0), 1e-15);
  EXPECT_EQ(config.control.uncertain_limit_scale, 0.5);
  const auto bad = Write("vehicle_wheels_bad.toml", "[command]\ninverse_b_damping = 2\n");
  EXPECT_TRUE(FailsWith(LoadVehicleConfigFile(bad, &config), StatusCode::kInvalidArgument,
                        "command.inverse_b_damping"));
}

TEST(VehicleConfig, ValuesOverrideDefaultsAndBadValuesNameTheKey) {
  VehicleConfig config;
  const auto good = Write("vehicle_good.toml",
                          "vehicle_id = 'r7'\n[loop]\nrate_hz = 50\nstate_rate_hz = 25\nspin_us = 150\n"
                          "warm_caches = false\ncpu = 1\n"
                          "[limits]\nvx = { max = 0.5, accel = 1.0 }\n[sim]\ncourse = 'step40'\n");
  ASSERT_EQ(Error(LoadVehicleConfigFile(good, &config)), "");
  EXPECT_EQ(config.vehicle_id, "r7");
  EXPECT_EQ(config.control.vehicle_id, "r7");
  EXPECT_EQ(config.loop_rate_hz, 50.0);
  EXPECT_EQ(config.spin_us, 150.0);
  EXPECT_FALSE(config.warm_caches);
  EXPECT_EQ(config.loop_cpu, 1);
  EXPECT_EQ(config.control.limits.axes[model::kVx].max_abs, 0.5);
  EXPECT_EQ(config.control.limits.axes[model::kVx].max_decel, 1.5);  // untouched
  EXPECT_EQ(config.sim.course, "step40");

  VehicleConfig unchanged;
  const auto bad = Write("vehicle_bad.toml", "[loop]\nrate_hz = 0\n");
  EXPECT_TRUE(FailsWith(LoadVehicleConfigFile(bad, &unchanged), StatusCode::kInvalidArgument,
                        "loop.rate_hz: must be in [1, 2000], got 0"));
  EXPECT_EQ(unchanged.loop_rate_hz, 100.0);  // nothing applied on error

  const auto cpu = Write("vehicle_cpu.toml", "[loop]\ncpu = -2\n");
  EXPECT_TRUE(FailsWith(LoadVehicleConfigFile(cpu, &unchanged), StatusCode::kInvalidArgument, "loop.cpu"));

  const auto typo = Write("vehicle_typo.toml", "[comand]\ncmd_timeout_s = 1\n");
  EXPECT_TRUE(FailsWith(LoadVehicleConfigFile(typo, &unchanged), StatusCode::kInvalidArgument,
                        "unknown key 'comand'"));

  const auto geometry = Write("vehicle_geom.toml", "[geometry]\nwheel_radius_m = -1\n");
  EXPECT_TRUE(
      FailsWith(LoadVehicleConfigFile(geometry, &unchanged), StatusCode::kInvalidArgument, "wheel_radius_m"));
}

TEST(VehicleConfig, ValidationCatchesInconsistentSettings) {
  VehicleConfig config;
  // A plant is any name (the registry resolves it at start-up), but never a path.
  config.plant = "hardware";
  EXPECT_TRUE(ValidateVehicleConfig(config).ok());
  config.plant = "../lib/evil";
  EXPECT_TRUE(FailsWith(ValidateVehicleConfig(config), StatusCode::kInvalidArgument, "plant"));
  config = VehicleConfig{};
  config.state_rate_hz = 500;
  EXPECT_TRUE(FailsWith(ValidateVehicleConfig(config), StatusCode::kInvalidArgument, "state_rate_hz"));
  config = VehicleConfig{};
  config.control.cmd_timeout_s = 0.015;  // less than two periods at 100 Hz
  EXPECT_TRUE(FailsWith(ValidateVehicleConfig(config), StatusCode::kInvalidArgument, "cmd_timeout_s"));
}

TEST(VehicleConfig, AMissingOrUnparsableFileIsNotFoundOrAParseErrorAndChangesNothing) {
  VehicleConfig config;
  EXPECT_TRUE(FailsWith(LoadVehicleConfigFile(::testing::TempDir() + "no_such_vehicle.toml", &config),
                        StatusCode::kNotFound, "no_such_vehicle.toml"));
  const auto broken = Write("vehicle_broken.toml", "[loop\nrate_hz = 50\n");
  EXPECT_TRUE(
      FailsWith(LoadVehicleConfigFile(broken, &config), StatusCode::kParseError, "vehicle_broken.toml"));
  EXPECT_EQ(config.loop_rate_hz, VehicleConfig{}.loop_rate_hz);
}

}  // namespace
}  // namespace rover::vehicle
