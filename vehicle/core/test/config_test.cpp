#include "rover/vehicle/config.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include "rover/common/units.hpp"

namespace rover::vehicle {
namespace {

// The message of a failed load or validation, "" when it succeeded.
std::string Error(const Status& status) { return status.ok() ? "" : status.message(); }

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(VehicleConfig, TheShippedConfigFileLoadsAndMatchesTheDefaults) {
  VehicleConfig config;
  std::string error;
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
  std::string error;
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
  error = Error(LoadVehicleConfigFile(bad, &config));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("command.inverse_b_damping"), std::string::npos) << error;
}

TEST(VehicleConfig, ValuesOverrideDefaultsAndBadValuesNameTheKey) {
  VehicleConfig config;
  std::string error;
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
  error = Error(LoadVehicleConfigFile(bad, &unchanged));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("loop.rate_hz: must be in [1, 2000], got 0"), std::string::npos) << error;
  EXPECT_EQ(unchanged.loop_rate_hz, 100.0);  // nothing applied on error

  const auto cpu = Write("vehicle_cpu.toml", "[loop]\ncpu = -2\n");
  error = Error(LoadVehicleConfigFile(cpu, &unchanged));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("loop.cpu"), std::string::npos) << error;

  const auto typo = Write("vehicle_typo.toml", "[comand]\ncmd_timeout_s = 1\n");
  error = Error(LoadVehicleConfigFile(typo, &unchanged));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("unknown key 'comand'"), std::string::npos) << error;

  const auto geometry = Write("vehicle_geom.toml", "[geometry]\nwheel_radius_m = -1\n");
  error = Error(LoadVehicleConfigFile(geometry, &unchanged));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("wheel_radius_m"), std::string::npos) << error;
}

TEST(VehicleConfig, ValidationCatchesInconsistentSettings) {
  VehicleConfig config;
  std::string error;
  // A plant is any name (the registry resolves it at start-up), but never a path.
  config.plant = "hardware";
  EXPECT_TRUE(ValidateVehicleConfig(config).ok());
  config.plant = "../lib/evil";
  error = Error(ValidateVehicleConfig(config));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("plant"), std::string::npos);
  config = VehicleConfig{};
  config.state_rate_hz = 500;
  error = Error(ValidateVehicleConfig(config));
  EXPECT_FALSE(error.empty());
  config = VehicleConfig{};
  config.control.cmd_timeout_s = 0.015;  // less than two periods at 100 Hz
  error = Error(ValidateVehicleConfig(config));
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace rover::vehicle
