#include "rover/vehicle/imu_config.hpp"

#include <array>

#include "rover/common/file.hpp"
#include "rover/common/format.hpp"
#include "rover/common/toml_config.hpp"
#include "rover/estimator/calibration_procedure.hpp"
#include "rover/common/units.hpp"

namespace rover::vehicle {
namespace {

Status ReadEigen3(const toml::table& t, const std::string& prefix, const char* key, Eigen::Vector3d* out) {
  std::array<double, 3> v{out->x(), out->y(), out->z()};
  ROVER_RETURN_IF_ERROR(config::ReadVector3(t, prefix, key, &v));
  *out = Eigen::Vector3d(v[0], v[1], v[2]);
  return Status::Ok();
}

// The optional sub-table `name` of `parent` ("imu.front"), or an error if it is not a table.
Status SubTable(const toml::table& parent, const std::string& prefix, const char* name,
                const toml::table** out) {
  *out = nullptr;
  const toml::node* node = parent.get(name);
  if (node == nullptr) return Status::Ok();
  *out = node->as_table();
  if (*out == nullptr) {
    return Status(StatusCode::kInvalidArgument, fmt::format("{}{}: expected a table", prefix, name));
  }
  return Status::Ok();
}

Status LoadMounting(const toml::table& t, const std::string& prefix, hw::ImuMounting* m) {
  Eigen::Vector3d rpy_deg = m->rpy_FI_rad * kRadToDeg;
  ROVER_RETURN_IF_ERROR(FirstError({config::CheckKnownKeys(t, prefix, {"lever_arm_m", "rpy_deg"}),
                                    ReadEigen3(t, prefix, "lever_arm_m", &m->p_FI_F_m),
                                    ReadEigen3(t, prefix, "rpy_deg", &rpy_deg)}));
  if (m->p_FI_F_m.norm() > 2.0) {
    return Status(StatusCode::kInvalidArgument,
                  prefix + ".lever_arm_m: must be within 2 m of the frame's point");
  }
  if (rpy_deg.cwiseAbs().maxCoeff() > 180.0) {
    return Status(StatusCode::kInvalidArgument, prefix + ".rpy_deg: each angle must be in [-180, 180]");
  }
  m->rpy_FI_rad = rpy_deg * kDegToRad;
  return Status::Ok();
}

}  // namespace

Status LoadImuTable(const toml::table& imu, ImuConfig* config) {
  ImuConfig c = *config;
  double joint_zero_max_deg = c.startup_joint_zero_max_rad * kRadToDeg;
  ROVER_RETURN_IF_ERROR(FirstError(
      {config::CheckKnownKeys(imu, "imu",
                              {"calibration_file", "startup_calibration_s", "startup_joint_zero_max_deg",
                               "vibration_cycles_per_rev", "body", "front", "rear"}),
       config::ReadString(imu, "imu", "calibration_file", &c.calibration_file),
       config::ReadDouble(imu, "imu", "startup_calibration_s", 0, 600, &c.startup_calibration_s),
       config::ReadDouble(imu, "imu", "startup_joint_zero_max_deg", 0, 10, &joint_zero_max_deg),
       config::ReadDouble(imu, "imu", "vibration_cycles_per_rev", 0, 1000, &c.vibration_cycles_per_rev)}));
  c.startup_joint_zero_max_rad = joint_zero_max_deg * kDegToRad;
  for (std::size_t k = 0; k < 3; ++k) {
    const toml::table* t = nullptr;
    ROVER_RETURN_IF_ERROR(SubTable(imu, "imu.", kImuNames[k], &t));
    if (t != nullptr)
      ROVER_RETURN_IF_ERROR(
          LoadMounting(*t, fmt::format("imu.{}", kImuNames[k]), &c.calibration.mounting[k]));
  }
  *config = std::move(c);
  return Status::Ok();
}

Status LoadImuCalibrationFile(const std::string& path, estimator::ImuCalibration* calibration) {
  auto parsed = config::ParseFile(path);
  if (!parsed.ok()) return parsed.status();
  const toml::table& root = *parsed;
  estimator::ImuCalibration c = *calibration;
  const double max_yaw_rad = estimator::CalibrationProcedureOptions{}.drive_max_yaw_alignment_rad;
  ROVER_RETURN_IF_ERROR(Annotate(config::CheckKnownKeys(root, "", {"body", "front", "rear"}), path));
  for (std::size_t k = 0; k < 3; ++k) {
    const toml::table* t = nullptr;
    ROVER_RETURN_IF_ERROR(Annotate(SubTable(root, "", kImuNames[k], &t), path));
    if (t == nullptr) {
      return Status(StatusCode::kInvalidArgument, fmt::format("{}: no [{}] table", path, kImuNames[k]));
    }
    const std::string prefix = kImuNames[k];
    ROVER_RETURN_IF_ERROR(Annotate(
        FirstError(
            {config::CheckKnownKeys(*t, prefix, {"gyro_bias_radps", "accel_bias_mps2", "yaw_alignment_rad"}),
             ReadEigen3(*t, prefix, "gyro_bias_radps", &c.gyro_bias_I_radps[k]),
             ReadEigen3(*t, prefix, "accel_bias_mps2", &c.accel_bias_I_mps2[k]),
             // Beyond the procedure's own limit (5 deg): a mounting to fix in the config.
             config::ReadDouble(*t, prefix, "yaw_alignment_rad", -max_yaw_rad, max_yaw_rad,
                                &c.yaw_alignment_rad[k])}),
        path));
    // Far beyond any MEMS offset: a file of another unit, or not a calibration.
    if (c.gyro_bias_I_radps[k].cwiseAbs().maxCoeff() > 0.5 ||
        c.accel_bias_I_mps2[k].cwiseAbs().maxCoeff() > 2.0) {
      return Status(
          StatusCode::kInvalidArgument,
          fmt::format("{}: {}: offsets beyond 0.5 rad/s or 2 m/s^2 are not an IMU's", path, prefix));
    }
  }
  *calibration = std::move(c);
  return Status::Ok();
}

Status WriteImuCalibrationFile(const std::string& path, const estimator::ImuCalibration& calibration,
                               const std::string& header) {
  std::string text = header;
  text +=
      "# Offsets in each IMU's own axes, subtracted from its samples; the yaw alignment turns its axes\n"
      "# about its frame's z after the mounting (docs/SENSORS.md).\n";
  auto vec = [](const Eigen::Vector3d& v) {
    return fmt::format("[{:.9g}, {:.9g}, {:.9g}]", v.x(), v.y(), v.z());
  };
  for (std::size_t k = 0; k < 3; ++k) {
    text += fmt::format("\n[{}]\ngyro_bias_radps = {}\naccel_bias_mps2 = {}\nyaw_alignment_rad = {:.9g}\n",
                        kImuNames[k], vec(calibration.gyro_bias_I_radps[k]),
                        vec(calibration.accel_bias_I_mps2[k]), calibration.yaw_alignment_rad[k]);
  }
  return WriteFileAtomically(path, text);
}

}  // namespace rover::vehicle
