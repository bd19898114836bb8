#include "rover/vehicle/config.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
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
  EXPECT_EQ(config.sim.imu, defaults.sim.imu);
  EXPECT_EQ(config.imu.startup_calibration_s, defaults.imu.startup_calibration_s);
  EXPECT_NEAR(config.imu.startup_joint_zero_max_rad, defaults.imu.startup_joint_zero_max_rad, 1e-15);
  // Its calibration file, the simulated IMU units', sits beside it and loads.
  EXPECT_EQ(config.imu.calibration_file, std::string(ROVER_SOURCE_DIR) + "/config/imu-calibration.toml");
  EXPECT_EQ(Error(LoadReferencedFiles(&config)), "");
  EXPECT_GT(config.imu.calibration.accel_bias_I_mps2[0].norm(), 0.0);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(config.imu.calibration.mounting[k].p_FI_F_m, defaults.imu.calibration.mounting[k].p_FI_F_m);
    EXPECT_EQ(config.imu.calibration.mounting[k].rpy_FI_rad, defaults.imu.calibration.mounting[k].rpy_FI_rad);
  }
  EXPECT_EQ(config.assist.prediction_rate_hz, defaults.assist.prediction_rate_hz);
  EXPECT_EQ(config.assist.speed_assist, defaults.assist.speed_assist);
  EXPECT_EQ(config.assist.stability_warn, defaults.assist.stability_warn);
  EXPECT_EQ(config.assist.stability_critical, defaults.assist.stability_critical);
  EXPECT_EQ(Error(ValidateVehicleConfig(config)), "");
}

// [assist]: the prediction, its warnings and the speed assistance.
TEST(VehicleConfig, AssistKeysLoadAndInconsistentOnesAreErrors) {
  VehicleConfig config;
  const auto good = Write("vehicle_assist.toml",
                          "[assist]\nprediction_rate_hz = 10\nspeed_assist = true\nstop_margin_m = 0.2\n"
                          "stability_warn = 0.6\nstability_critical = 0.3\n");
  ASSERT_EQ(Error(LoadVehicleConfigFile(good, &config)), "");
  EXPECT_EQ(config.assist.prediction_rate_hz, 10.0);
  EXPECT_TRUE(config.assist.speed_assist);
  EXPECT_EQ(config.assist.stop_margin_m, 0.2);
  EXPECT_EQ(config.assist.stability_critical, 0.3);
  const auto unknown = Write("vehicle_assist_unknown.toml", "[assist]\nspeed_asist = true\n");
  EXPECT_TRUE(
      FailsWith(LoadVehicleConfigFile(unknown, &config), StatusCode::kInvalidArgument, "speed_asist"));
  VehicleConfig c;
  c.assist.speed_assist = true;
  c.assist.prediction_rate_hz = 0.0;  // assistance without the prediction it acts on
  EXPECT_TRUE(FailsWith(ValidateVehicleConfig(c), StatusCode::kInvalidArgument, "assist.speed_assist"));
  c = VehicleConfig{};
  c.assist.stability_critical = 0.7;
  EXPECT_TRUE(FailsWith(ValidateVehicleConfig(c), StatusCode::kInvalidArgument, "assist.stability_critical"));
}

// [imu]: the mountings and the start-up calibration; bad values name their key.
TEST(VehicleConfig, ImuMountingsLoadAndBadValuesNameTheKey) {
  VehicleConfig config;
  const auto good = Write("vehicle_imu.toml",
                          "[sim]\nimu = \"datasheet\"\n[imu]\nstartup_calibration_s = 2.5\n"
                          "startup_joint_zero_max_deg = 2.0\n"
                          "[imu.front]\nlever_arm_m = [0.05, -0.1, 0.02]\nrpy_deg = [0, 0, 90]\n");
  ASSERT_EQ(Error(LoadVehicleConfigFile(good, &config)), "");
  EXPECT_EQ(config.sim.imu, "datasheet");
  EXPECT_EQ(config.imu.startup_calibration_s, 2.5);
  EXPECT_NEAR(config.imu.startup_joint_zero_max_rad, 2.0 * rover::kDegToRad, 1e-15);
  EXPECT_EQ(config.imu.calibration.mounting[1].p_FI_F_m, Eigen::Vector3d(0.05, -0.1, 0.02));
  EXPECT_NEAR(config.imu.calibration.mounting[1].rpy_FI_rad.z(), rover::kPi / 2.0, 1e-15);
  EXPECT_EQ(config.imu.calibration.mounting[0].p_FI_F_m, Eigen::Vector3d::Zero());
  const std::pair<const char*, const char*> bad[] = {
      {"[imu.rear]\nrpy_deg = [0, 200, 0]\n", "imu.rear.rpy_deg"},
      {"[imu.body]\nlever_arm_m = [3, 0, 0]\n", "imu.body.lever_arm_m"},
      {"[imu.body]\nlever = [0, 0, 0]\n", "imu.body.lever"},
      {"[imu]\nfront = 1\n", "imu.front: expected a table"},
      {"[imu]\nstartup_calibration_s = -1\n", "imu.startup_calibration_s"},
      {"[imu]\nstartup_joint_zero_max_deg = 11\n", "imu.startup_joint_zero_max_deg"},
      {"[sim]\nimu = \"perfect\"\n", "sim.imu"},
  };
  for (const auto& [text, key] : bad) {
    EXPECT_TRUE(FailsWith(LoadVehicleConfigFile(Write("vehicle_imu_bad.toml", text), &config),
                          StatusCode::kInvalidArgument, key))
        << text;
  }
}

// A calibration file written is the calibration read back; a missing, malformed or
// implausible one is an error naming the file (and the key), and changes nothing.
TEST(VehicleConfig, ImuCalibrationFilesRoundTripAndBadOnesAreErrors) {
  estimator::ImuCalibration written;
  written.gyro_bias_I_radps[0] = {0.0123, -0.0045, 0.00071};
  written.accel_bias_I_mps2[2] = {0.12, -0.2, 0.031};
  written.yaw_alignment_rad[1] = -0.0123;
  const std::string path = ::testing::TempDir() + "imu_calibration.toml";
  ASSERT_EQ(Error(WriteImuCalibrationFile(path, written, "# test\n")), "");
  VehicleConfig config;
  config.imu.calibration_file = path;
  ASSERT_EQ(Error(LoadReferencedFiles(&config)), "");
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_LT((config.imu.calibration.gyro_bias_I_radps[k] - written.gyro_bias_I_radps[k]).norm(), 1e-12);
    EXPECT_LT((config.imu.calibration.accel_bias_I_mps2[k] - written.accel_bias_I_mps2[k]).norm(), 1e-12);
    EXPECT_NEAR(config.imu.calibration.yaw_alignment_rad[k], written.yaw_alignment_rad[k], 1e-12);
  }
  const std::pair<std::string, std::string> bad[] = {
      {"[body]\ngyro_bias_radps = [0, 0, 0]\n[front]\n", "no [rear] table"},
      {"[body]\n[front]\n[rear]\ngyro_bias_radps = [1, 0, 0]\n", "rear: offsets beyond"},
      {"[body]\n[front]\n[rear]\ngyro = [0, 0, 0]\n", "rear.gyro"},
      {"[body]\n[front]\nyaw_alignment_rad = 0.2\n[rear]\n", "front.yaw_alignment_rad: must be in"},
      {"[body\n", "imu.calibration_file: "},
  };
  for (const auto& [text, message] : bad) {
    VehicleConfig c;
    c.imu.calibration_file = Write("imu_calibration_bad.toml", text);
    EXPECT_TRUE(FailsWith(LoadReferencedFiles(&c), StatusCode::kInvalidArgument, message) ||
                FailsWith(LoadReferencedFiles(&c), StatusCode::kParseError, message))
        << text;
    EXPECT_EQ(c.imu.calibration.gyro_bias_I_radps[2], Eigen::Vector3d::Zero());
  }
  VehicleConfig missing;
  missing.imu.calibration_file = ::testing::TempDir() + "no_such_calibration.toml";
  EXPECT_TRUE(FailsWith(LoadReferencedFiles(&missing), StatusCode::kNotFound, "imu.calibration_file"));
}

// A relative calibration file in a config file is beside that config, wherever the
// process runs from; an absolute one, or one a flag gives later, is taken as written.
TEST(VehicleConfig, ARelativeCalibrationFileIsBesideItsConfig) {
  const std::string dir = ::testing::TempDir() + "config_dir_test";
  std::filesystem::create_directories(dir);
  const std::string cal = dir + "/units.toml";
  ASSERT_EQ(Error(WriteImuCalibrationFile(cal, estimator::ImuCalibration{}, "# test\n")), "");
  const std::string path = dir + "/vehicle.toml";
  std::ofstream(path) << "[imu]\ncalibration_file = \"units.toml\"\n";
  VehicleConfig config;
  ASSERT_EQ(Error(LoadVehicleConfigFile(path, &config)), "");
  EXPECT_EQ(std::filesystem::path(config.imu.calibration_file), std::filesystem::path(cal));
  EXPECT_EQ(Error(LoadReferencedFiles(&config)), "");
  std::ofstream(path) << "[imu]\ncalibration_file = \"/abs/units.toml\"\n";
  ASSERT_EQ(Error(LoadVehicleConfigFile(path, &config)), "");
  EXPECT_EQ(config.imu.calibration_file, "/abs/units.toml");
  std::ofstream(path) << "[imu]\nstartup_calibration_s = 1.0\n";
  VehicleConfig flagged;
  flagged.imu.calibration_file = "from_a_flag.toml";
  ASSERT_EQ(Error(LoadVehicleConfigFile(path, &flagged)), "");
  EXPECT_EQ(flagged.imu.calibration_file, "from_a_flag.toml");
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
