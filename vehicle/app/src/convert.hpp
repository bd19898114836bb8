#pragma once
// Conversions at the DDS edge of the vehicle: IDL <-> the pure libraries' types.
#include "geometry_msgsPubSubTypes.h"
#include "rover/vehicle/loop.hpp"
#include "rover/common/stats.hpp"
#include "rover/control/command.hpp"
#include "rover/control/controller.hpp"
#include "rover/hw/sensor_frame.hpp"
#include "rover/ros/odometry.hpp"
#include "rover/assist/predictor.hpp"
#include "rover/assist/terrain_memory.hpp"
#include "rover/assist/warnings.hpp"
#include "rover/vehicle/config.hpp"
#include "rover/vehicle/cycle.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::vehicle {

control::BodyTwistCommand FromIdl(const msg::BodyTwistCommand& in);
control::CmdVel FromIdl(const geometry_msgs::msg::dds_::Twist_& in);
control::EmergencyStop FromIdl(const msg::EmergencyStop& in);

struct StateExtras {
  int64_t stamp_ns = 0;
  uint64_t seq = 0;
  const ros::DeadReckoning* odometry = nullptr;  ///< the pose (identity without one)
};
void ToIdl(const VehicleConfig& config, const CycleOutput& cycle, const StateExtras& extras,
           msg::VehicleState* out);
void ToIdl(const VehicleConfig& config, const std::vector<double>& terrain_x_m,
           const std::vector<double>& terrain_z_m, int64_t stamp_ns, msg::VehicleDescription* out);

/// Percentiles and formatting: call off the control loop.
void ToIdl(const VehicleConfig& config, const LoopDiagnostics& loop, const char* plant_kind, uint64_t seq,
           msg::Diagnostics* out);

msg::VehicleMode ToIdl(control::Mode mode);

/// What a prediction message needs besides the prediction (src/prediction_convert.cpp):
/// its stamp and seqs, the memory it was made on, the odometry pose it starts from
/// (the memory's along-track frame is laid along today's heading from it), the warning.
struct PredictionExtras {
  int64_t stamp_ns = 0;
  uint64_t seq = 0;
  uint64_t state_seq = 0;
  const assist::TerrainMemory* memory = nullptr;
  Eigen::Vector3d p_odom_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  const assist::Warning* warning = nullptr;
  model::Twist command;
};
void ToIdl(const VehicleConfig& config, const assist::Prediction& p, const PredictionExtras& extras,
           msg::Prediction* out);

}  // namespace rover::vehicle
