#pragma once
// The rover's kinematic tree in ROS terms (REP-103 axes, REP-105 frame names): links,
// joints, the URDF generated from the model's geometry, the TF transforms of the
// current configuration and the joint-state vector. Pure.
//
// Tree (names without the configurable prefix):
//   base_link                      B at O (the central pod)
//     {front,rear}_pitch_joint     revolute about y at the pivot J_j        -> {front,rear}_link
//       {front,rear}_roll_joint    revolute about x_link                     -> {front,rear}_pod_link (P_j)
//         {front,rear}_{right,left}_wheel_joint   continuous about y, at C_j -/+ d y_P
//     central_{right,left}_wheel_joint            continuous about y, at C_0 -/+ d y_B
//     imu_link, and {front,rear}_imu_link on the pods: fixed (rt/tf_static)
// so that R_BP = Ry(alpha) Rx(beta) and the wheel centres are the model's
// (rover::model::ComputePodFrames).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

#include "rover/estimator/estimator.hpp"

#include "rover/model/geometry.hpp"

namespace rover::ros {

/// Frame names (config [ros]); `prefix` is prepended to every robot frame and joint
/// (several robots in one TF tree), not to the odom frame.
struct FrameNames {
  std::string odom = "odom";
  std::string base = "base_link";
  std::string prefix;
};

struct Transform {
  std::string parent;
  std::string child;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

/// What the moving joints are at one instant. The passive joints are the estimator's
/// pod estimates as the vehicle holds them (alpha, beta and their rates; the rest of
/// PodEstimate is not used here).
struct JointInputs {
  estimator::PodEstimate front;
  estimator::PodEstimate rear;
  /// Model wheel order [FR, FL, CR, CL, RR, RL].
  std::array<double, model::kNumWheels> wheel_angle_rad{};
  std::array<double, model::kNumWheels> wheel_rate_radps{};
};

struct JointStateVector {
  std::vector<std::string> name;
  std::vector<double> position;
  std::vector<double> velocity;
};

class RobotTree {
 public:
  RobotTree(const model::Geometry& geometry, FrameNames names);

  /// Moving joints in the order of the joint-state vector: the four passive joints
  /// (front pitch, front roll, rear pitch, rear roll), then the six wheels in the
  /// model's order.
  [[nodiscard]] const std::vector<std::string>& moving_joints() const { return moving_joints_; }
  [[nodiscard]] JointStateVector JointStates(const JointInputs& in) const;
  /// base_link -> ... -> wheels for the configuration (rt/tf, without odom -> base_link).
  [[nodiscard]] std::vector<Transform> MovingTransforms(const JointInputs& in) const;
  /// The fixed joints (rt/tf_static).
  [[nodiscard]] std::vector<Transform> StaticTransforms() const;
  /// URDF 1.0 text of the tree: revolute passive joints (limited to +-90 deg), continuous
  /// wheels, fixed IMU frames; boxes and cylinders as visuals so viewers draw it.
  [[nodiscard]] std::string Urdf(const std::string& robot_name) const;

  [[nodiscard]] const FrameNames& names() const { return names_; }
  [[nodiscard]] std::string Frame(const std::string& bare) const { return names_.prefix + bare; }
  /// Child link of each wheel joint, model order.
  [[nodiscard]] std::string WheelLink(std::size_t wheel) const;
  /// Wheel centre of each wheel in B from the geometry and the passive joints alone
  /// (the reference the TF tree is checked against).
  [[nodiscard]] Eigen::Vector3d WheelCentre_B(std::size_t wheel, const JointInputs& in) const;

 private:
  model::Geometry geometry_;
  FrameNames names_;
  std::vector<std::string> moving_joints_;
};

/// Names of the six wheels in the model's order ("front_right", ...).
[[nodiscard]] const std::array<const char*, model::kNumWheels>& WheelNames();

}  // namespace rover::ros
