#include "rover/scene/scene.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <map>

#include "rover/model/screws.hpp"

namespace rover::scene {
namespace {

rover::msg::VehicleState State() {
  rover::msg::VehicleState s;
  s.stamp_ns(1'700'000'000'123'456'789);
  s.front().alpha_rad(-0.3);
  s.front().beta_rad(0.1);
  s.front().gamma_rad(-0.4);
  s.rear().alpha_rad(0.2);
  s.gamma0_rad(0.05);
  s.position_w_m().x(1.5);
  s.orientation_wb().w(1.0);
  s.sigma(2.0);
  s.sigma_c(0.5);
  s.climb_margin(1.3);
  // Force ellipsoid: semi-axes 400, 200, 100 N along z, x, y of B.
  s.traction().force_semi_axes_n({400.0, 200.0, 100.0});
  s.traction().force_axes_b({0, 0, 1, 1, 0, 0, 0, 1, 0});
  s.traction().moment_semi_axes_nm({50.0, 20.0, 10.0});
  s.traction().moment_axes_b({1, 0, 0, 0, 1, 0, 0, 0, 1});
  return s;
}

Eigen::Isometry3d Iso(const foxglove::FrameTransform& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(t.translation().x(), t.translation().y(), t.translation().z());
  X.linear() = Eigen::Quaterniond(t.rotation().w(), t.rotation().x(), t.rotation().y(), t.rotation().z())
                   .toRotationMatrix();
  return X;
}

TEST(Scene, FrameTreeMatchesTheModel) {
  SceneBuilder builder;
  const auto state = State();
  const auto tf = builder.Transforms(state);
  std::map<std::string, foxglove::FrameTransform> by_child;
  for (const auto& t : tf.transforms()) by_child[t.child_frame_id()] = t;
  ASSERT_EQ(by_child.size(), 13u);  // body, 3 pods, 6 wheels, 3 contact frames
  EXPECT_EQ(by_child["body"].parent_frame_id(), "world");
  EXPECT_EQ(by_child["pod_front"].parent_frame_id(), "body");
  EXPECT_EQ(by_child["wheel_front_left"].parent_frame_id(), "pod_front");
  EXPECT_EQ(by_child["contact_rear"].parent_frame_id(), "pod_rear");
  EXPECT_EQ(by_child["body"].timestamp().sec(), 1'700'000'000u);
  EXPECT_EQ(by_child["body"].timestamp().nsec(), 123'456'789u);

  // Body -> pod -> K reproduces the model's contact frame.
  model::Geometry g;
  model::Configuration c;
  c.front = {-0.3, 0.1, -0.4};
  c.rear = {0.2, 0.0, 0.0};
  c.gamma0_rad = 0.05;
  for (const auto& [pod, name] : {std::pair{model::kFrontPod, "front"}, std::pair{model::kRearPod, "rear"},
                                  std::pair{model::kCentralPod, "central"}}) {
    const auto f = model::ComputePodFrames(g, c, pod);
    const Eigen::Isometry3d X_BK =
        Iso(by_child[std::string("pod_") + name]) * Iso(by_child[std::string("contact_") + name]);
    EXPECT_LT((X_BK.translation() - f.X_BK.translation()).norm(), 1e-9) << name;
    EXPECT_LT((X_BK.linear() - f.X_BK.rotation()).norm(), 1e-9) << name;
  }
  // Wheels sit at the axle +- half track: the left one is +y.
  EXPECT_NEAR(by_child["wheel_central_left"].translation().y(), g.half_track_m, 1e-12);
  EXPECT_NEAR(by_child["wheel_central_right"].translation().y(), -g.half_track_m, 1e-12);
}

TEST(Scene, EllipsoidsAreOrientedAndScaled) {
  SceneOptions options;
  SceneBuilder builder(options);
  const auto update = builder.Update(State());
  const foxglove::SceneEntity* force = nullptr;
  for (const auto& e : update.entities()) {
    if (e.id() == "traction_force") force = &e;
  }
  ASSERT_NE(force, nullptr);
  ASSERT_EQ(force->spheres().size(), 1u);
  const auto& s = force->spheres()[0];
  EXPECT_EQ(force->frame_id(), "body");
  EXPECT_NEAR(s.size().x(), 2 * 400.0 * options.force_scale_m_per_n, 1e-12);
  EXPECT_NEAR(s.size().z(), 2 * 100.0 * options.force_scale_m_per_n, 1e-12);
  const Eigen::Quaterniond q(s.pose().orientation().w(), s.pose().orientation().x(),
                             s.pose().orientation().y(), s.pose().orientation().z());
  // The sphere's x axis is the largest semi-axis: z of B.
  EXPECT_LT((q * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitZ()).norm(), 1e-9);
  EXPECT_LT((q * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitX()).norm(), 1e-9);
  // Climb margin 1.3 >= margin_green: green.
  EXPECT_GT(s.color().g(), 0.99);
  EXPECT_LT(s.color().r(), 0.01);
}

TEST(Scene, ColourRampAndNonFiniteInput) {
  SceneOptions o;
  EXPECT_GT(TractionColor(0.5, 1.0, 1.0, o).r(), 0.99);
  EXPECT_LT(TractionColor(0.5, 1.0, 1.0, o).g(), 0.01);
  const auto mid = TractionColor(1.0, 0.0, 1.0, o);
  EXPECT_NEAR(mid.r(), 1.0, 1e-9);
  EXPECT_NEAR(mid.g(), 1.0, 1e-9);
  EXPECT_NEAR(mid.a(), 0.25, 1e-9);
  EXPECT_NEAR(TractionColor(NAN, 1.0, 1.0, o).r(), 0.6, 1e-9);

  auto state = State();
  state.traction().force_semi_axes_n({NAN, 1.0, 1.0});
  state.front().alpha_rad(NAN);
  SceneBuilder builder;
  const auto update = builder.Update(state);
  const auto tf = builder.Transforms(state);
  for (const auto& t : tf.transforms()) EXPECT_TRUE(std::isfinite(t.translation().x()));
  for (const auto& e : update.entities()) {
    if (e.id() == "traction_force") {
      EXPECT_TRUE(e.spheres().empty());
    }
  }
}

TEST(Scene, TerrainFromTheDescription) {
  rover::msg::VehicleDescription d;
  d.wheel_radius_m(0.3);
  d.half_track_m(0.4);
  d.terrain_x_m({0.0, 1.0, 2.0});
  d.terrain_z_m({0.0, 0.0, 0.4});
  SceneBuilder builder;
  builder.SetDescription(d);
  const auto update = builder.Update(State());
  bool found = false;
  for (const auto& e : update.entities()) {
    if (e.id() != "terrain") continue;
    found = true;
    EXPECT_EQ(e.frame_id(), "world");
    ASSERT_EQ(e.lines().size(), 2u);
    EXPECT_EQ(e.lines()[0].type(), foxglove::LineType::LINE_STRIP);
    ASSERT_EQ(e.lines()[0].points().size(), 3u);
    EXPECT_DOUBLE_EQ(e.lines()[0].points()[2].z(), 0.4);
    EXPECT_DOUBLE_EQ(e.lines()[0].points()[2].y(), 0.4);
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace rover::scene
