#include "rover/ros/robot_tree.hpp"

#include <gtest/gtest.h>

#include <map>
#include <regex>

#include "rover/model/screws.hpp"

namespace rover::ros {
namespace {

// Composes the TF tree from base_link down to `frame` (origin of `frame` in base_link).
Eigen::Isometry3d InBase(const std::vector<Transform>& tf, const std::string& base,
                         const std::string& frame) {
  std::map<std::string, const Transform*> by_child;
  for (const auto& t : tf) by_child[t.child] = &t;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  std::string f = frame;
  while (f != base) {
    const auto it = by_child.find(f);
    if (it == by_child.end()) {
      ADD_FAILURE() << "frame " << f << " has no parent";
      return X;
    }
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.linear() = it->second->rotation.toRotationMatrix();
    step.translation() = it->second->translation;
    X = step * X;
    f = it->second->parent;
  }
  return X;
}

TEST(RobotTree, WheelCentresFromTfEqualTheModelsGeometry) {
  model::Geometry g;
  g.front.p_OJ_B = {0.05, 0.0, 0.01};  // not at O: the pivot offset must show up
  const RobotTree tree(g, FrameNames{});
  JointInputs in;
  in.front.alpha_rad = -0.3;
  in.front.beta_rad = 0.1;
  in.rear.alpha_rad = 0.25;
  in.rear.beta_rad = -0.15;
  in.wheel_angle_rad = {1.0, -2.0, 3.0, 0.5, -0.7, 12.0};
  const auto tf = tree.MovingTransforms(in);
  model::Configuration q;
  q.front.alpha_rad = in.front.alpha_rad;
  q.front.beta_rad = in.front.beta_rad;
  q.rear.alpha_rad = in.rear.alpha_rad;
  q.rear.beta_rad = in.rear.beta_rad;
  constexpr std::array<int, 6> kPod{1, 1, 0, 0, 2, 2};
  for (std::size_t w = 0; w < 6; ++w) {
    const Eigen::Vector3d from_tf = InBase(tf, "base_link", tree.WheelLink(w)).translation();
    EXPECT_LT((from_tf - tree.WheelCentre_B(w, in)).norm(), 1e-9) << w;
    // Against the model's own frames: axle midpoint C_j plus/minus d along the pod's y.
    const model::PodFrames f = model::ComputePodFrames(g, q, kPod[w]);
    const Eigen::Vector3d y_P = f.X_BK.rotation().col(1);
    const Eigen::Vector3d expected = f.p_OC_B + (w % 2 == 0 ? -1.0 : 1.0) * g.half_track_m * y_P;
    EXPECT_LT((from_tf - expected).norm(), 1e-9) << w;
  }
}

TEST(RobotTree, UrdfJointsMatchTheJointStatesAndTheTree) {
  const RobotTree tree(model::Geometry{}, FrameNames{"odom", "base_link", "r1/"});
  const std::string urdf = tree.Urdf("rover");
  const std::regex joint_re("<joint name=\"([^\"]+)\" type=\"([a-z]+)\">");
  std::map<std::string, std::string> types;
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), joint_re); it != std::sregex_iterator();
       ++it) {
    types[(*it)[1]] = (*it)[2];
  }
  for (const auto& name : tree.moving_joints()) {
    ASSERT_TRUE(types.count(name)) << name;
    const bool wheel = name.find("wheel") != std::string::npos;
    EXPECT_EQ(types[name], wheel ? "continuous" : "revolute") << name;
  }
  EXPECT_EQ(types.size(), tree.moving_joints().size() + 3);  // + 3 fixed IMU joints
  EXPECT_NE(urdf.find("<link name=\"r1/base_link\">"), std::string::npos);
  // Every TF child (moving and static) is a URDF link.
  auto tf = tree.MovingTransforms(JointInputs{});
  const auto statics = tree.StaticTransforms();
  tf.insert(tf.end(), statics.begin(), statics.end());
  for (const auto& t : tf) {
    EXPECT_NE(urdf.find("<link name=\"" + t.child + "\">"), std::string::npos) << t.child;
  }
  const auto js = tree.JointStates(JointInputs{});
  EXPECT_EQ(js.name.size(), 10u);
  EXPECT_EQ(js.position.size(), 10u);
  EXPECT_EQ(js.velocity.size(), 10u);
}

TEST(RobotTreeDeathTest, WheelIndicesPastTheSixWheelsAbort) {
  const RobotTree tree(model::Geometry{}, FrameNames{});
  EXPECT_DEATH((void)tree.WheelLink(6), "wheel must be 0..5");
  EXPECT_DEATH((void)tree.WheelCentre_B(6, JointInputs{}), "wheel must be 0..5");
}

}  // namespace
}  // namespace rover::ros
