#pragma once
// Where an IMU sits in the frame it measures (B for the body IMU, Pj for pod j): its
// lever arm from the frame's reference point (O for the body, the axle midpoint Cj for a
// pod) and the rotation of its sensing axes I. A SensorFrame's IMU samples are in I; the
// vehicle's configuration names the mounting of each IMU, the estimator turns samples
// into F (rover::estimator's ImuCorrection), and the simulator measures at it. No DDS.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>

namespace rover::hw {

struct ImuMounting {
  Eigen::Vector3d p_FI_F_m = Eigen::Vector3d::Zero();    ///< IMU point from O / Cj, in F [m]
  Eigen::Vector3d rpy_FI_rad = Eigen::Vector3d::Zero();  ///< roll, pitch, yaw of I in F [rad]

  /// R_FI = Rz(yaw) Ry(pitch) Rx(roll): a vector in I, expressed in F.
  [[nodiscard]] Eigen::Matrix3d R_FI() const {
    return (Eigen::AngleAxisd(rpy_FI_rad.z(), Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(rpy_FI_rad.y(), Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(rpy_FI_rad.x(), Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
  }
};

/// The three IMUs' mountings, [0] body, [1] front pod, [2] rear pod (as SensorFrame).
using ImuMountings = std::array<ImuMounting, 3>;

}  // namespace rover::hw
