#pragma once
// The vehicle's ROS 2 standard outputs (docs/ROS2.md): rt/odom, rt/tf, rt/tf_static,
// rt/joint_states, rt/diagnostics, rt/robot_description, in ROS 2's wire types. The
// state thread calls it on its copies of the cycle's output; nothing here runs in the
// control loop. The kinematics, odometry and levels are rover::ros (pure); this is the
// conversion to the IDL types and the DDS writes.
#include <memory>
#include <string>

#include "convert.hpp"
#include "ros2_msgsPubSubTypes.h"
#include "rover/dds/endpoint.hpp"
#include "rover/ros/diagnostics.hpp"
#include "rover/ros/odometry.hpp"
#include "rover/ros/robot_tree.hpp"
#include "rover/vehicle/config.hpp"
#include "rover/vehicle/cycle.hpp"

namespace rover::vehicle {

class RosOutputs {
 public:
  /// The endpoint's error when one cannot be created. Writes rt/tf_static and
  /// rt/robot_description (transient local) once, here.
  [[nodiscard]] static Result<std::unique_ptr<RosOutputs>> Create(dds::Participant& participant,
                                                                  const VehicleConfig& config,
                                                                  int64_t stamp_ns);

  /// One state snapshot (after ComputeMonitoring) and the vehicle's odometry after it:
  /// rt/odom, TF, joint states.
  void PublishState(const CycleOutput& out, const ros::DeadReckoning& odometry, int64_t stamp_ns);
  /// Once per diagnostics period, with the newest state snapshot.
  void PublishDiagnostics(const LoopDiagnostics& loop, const CycleOutput& latest, const char* plant_kind,
                          int64_t stamp_ns);

  [[nodiscard]] const ros::RobotTree& tree() const { return tree_; }

 private:
  RosOutputs(const VehicleConfig& config);

  VehicleConfig config_;
  ros::RobotTree tree_;
  control::Counters previous_counters_;
  uint64_t previous_missed_ = 0;

  std::unique_ptr<dds::Writer<nav_msgs::msg::dds_::Odometry_PubSubType>> odom_;
  std::unique_ptr<dds::Writer<tf2_msgs::msg::dds_::TFMessage_PubSubType>> tf_;
  std::unique_ptr<dds::Writer<tf2_msgs::msg::dds_::TFMessage_PubSubType>> tf_static_;
  std::unique_ptr<dds::Writer<sensor_msgs::msg::dds_::JointState_PubSubType>> joints_;
  std::unique_ptr<dds::Writer<diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType>> diag_;
  std::unique_ptr<dds::Writer<std_msgs::msg::dds_::String_PubSubType>> description_;
  // Reused messages: the sequences keep their capacity.
  nav_msgs::msg::dds_::Odometry_ odom_msg_;
  tf2_msgs::msg::dds_::TFMessage_ tf_msg_;
  sensor_msgs::msg::dds_::JointState_ joints_msg_;
};

/// ROS 2 time of a Unix-epoch nanosecond stamp.
builtin_interfaces::msg::dds_::Time_ RosTime(int64_t stamp_ns);

}  // namespace rover::vehicle

namespace rover::vehicle {
/// rt/cmd_vel as a TwistStamped (cmd_vel.stamped = true): the twist and its header stamp.
control::CmdVel FromIdl(const geometry_msgs::msg::dds_::TwistStamped_& in);
}  // namespace rover::vehicle
