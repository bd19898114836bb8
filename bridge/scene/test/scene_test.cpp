#include "rover/scene/scene.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <map>
#include <string>

#include "rover/common/units.hpp"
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

// ---- the prediction (rt/rover/prediction) -------------------------------------------

constexpr double kAxleZ = 0.24;
constexpr double kStepZ = 0.30;

/// The central axle at x = 1.5 + d (on a 0.30 m step from d = 0.5 m), the end axles
/// 0.55 m ahead and behind, heading `yaw` about the state's position; stability 1
/// before 0.5 m, 0.4 up to 1.0 m, 0.1 beyond; the central pod traced up to 0.6 m, the
/// front only at 0, the rear everywhere; the last sample out of reach; a rear riser
/// the pod cannot climb at 1.0 m.
rover::msg::Prediction MakePrediction(double yaw = 0.0) {
  rover::msg::Prediction p;
  p.vehicle_id("rover1");
  p.stamp_ns(1'700'000'000'100'000'000);
  p.valid(true);
  p.stability_warn(0.5);
  p.stability_critical(0.25);
  const Eigen::Vector3d origin(1.5, 0.0, 0.0);
  const Eigen::Vector3d along(std::cos(yaw), std::sin(yaw), 0.0);
  for (int k = 0; k <= 30; ++k) {
    rover::msg::PredictedConfiguration c;
    const double d = 0.05 * k;
    c.distance_m(d);
    c.placed(k < 30);
    c.known({k == 0, d <= 0.6 + 1e-9, true});
    const double z = kAxleZ + (d >= 0.5 - 1e-9 ? kStepZ : 0.0);
    const double offsets[3] = {0.55, 0.0, -0.55};  // [front, central, rear]
    for (std::size_t j = 0; j < 3; ++j) {
      const Eigen::Vector3d a = origin + (d + offsets[j]) * along + Eigen::Vector3d(0.0, 0.0, z);
      c.axle_odom_m()[j].x(a.x());
      c.axle_odom_m()[j].y(a.y());
      c.axle_odom_m()[j].z(a.z());
    }
    c.stability(d < 0.5 - 1e-9 ? 1.0 : d <= 1.0 + 1e-9 ? 0.4 : 0.1);
    p.samples().push_back(c);
  }
  for (int i = 0; i <= 20; ++i) {
    rover::msg::PathPose pose;
    const Eigen::Vector3d a = origin + 0.05 * i * along;
    pose.x_m(a.x());
    pose.y_m(a.y());
    pose.yaw_rad(yaw);
    p.path().push_back(pose);
  }
  rover::msg::RiserAhead r;
  r.pod(2);
  r.height_m(0.30);
  r.complete(true);
  r.distance_m(1.0);
  r.climb_margin(0.8);
  r.climbable(false);
  p.risers().push_back(r);
  return p;
}

rover::msg::VehicleState StateOf(const std::string& vehicle_id) {
  auto s = State();
  s.vehicle_id(vehicle_id);
  return s;
}

const foxglove::SceneEntity* Find(const foxglove::SceneUpdate& u, const std::string& id) {
  for (const auto& e : u.entities()) {
    if (e.id() == id) return &e;
  }
  return nullptr;
}

Eigen::Vector3d At(const foxglove::ObjectPose& pose) {
  return {pose.position().x(), pose.position().y(), pose.position().z()};
}

enum class Band { kGreen, kAmber, kRed, kGrey };

Band BandOf(const foxglove::RgbaColor& c) {
  if (std::abs(c.r() - c.g()) < 0.05 && std::abs(c.g() - c.b()) < 0.05) return Band::kGrey;
  if (c.g() > 0.6 && c.r() < 0.3) return Band::kGreen;
  if (c.r() > 0.8 && c.g() > 0.5) return Band::kAmber;
  return Band::kRed;
}

TEST(ScenePrediction, GhostColourBands) {
  SceneOptions o;
  const rover::msg::Prediction p = MakePrediction();  // the vehicle's 0.5 / 0.25
  EXPECT_EQ(BandOf(GhostColor(0.9, true, p, o)), Band::kGreen);
  EXPECT_EQ(BandOf(GhostColor(0.5, true, p, o)), Band::kGreen);  // the warn threshold itself is ok
  EXPECT_EQ(BandOf(GhostColor(0.49, true, p, o)), Band::kAmber);
  EXPECT_EQ(BandOf(GhostColor(0.24, true, p, o)), Band::kRed);
  EXPECT_EQ(BandOf(GhostColor(0.9, false, p, o)), Band::kGrey);
  EXPECT_EQ(BandOf(GhostColor(NAN, true, p, o)), Band::kGrey);
  EXPECT_NEAR(GhostColor(0.9, true, p, o).a(), o.ghost_alpha, 1e-12);
  // The bands are the vehicle's: a vehicle configured to warn below 0.7 colours 0.6 amber.
  rover::msg::Prediction cautious = p;
  cautious.stability_warn(0.7);
  EXPECT_EQ(BandOf(GhostColor(0.6, true, cautious, o)), Band::kAmber);
}

// Every 25 cm of travel a bar at each predicted axle, across the track, in the fixed
// frame, with the colour of the sample's stability band per pod (grey where the pod's
// ground was not traced); the sample out of reach has no ghost.
TEST(ScenePrediction, GhostsEveryQuarterMetreAtThePredictedAxles) {
  SceneBuilder builder;
  const auto p = MakePrediction();
  builder.SetPrediction(p);
  const auto update = builder.Update(StateOf("rover1"));
  const auto* ghosts = Find(update, "prediction_ghosts");
  ASSERT_NE(ghosts, nullptr);
  EXPECT_EQ(ghosts->frame_id(), "world");
  // d = 0, 0.25, ..., 1.25 (1.5 is out of reach): 6 configurations x 3 axles.
  ASSERT_EQ(ghosts->cylinders().size(), 18u);
  ASSERT_EQ(ghosts->lines().size(), 6u);
  const model::Geometry g;
  const std::array<double, 6> distances{0.0, 0.25, 0.5, 0.75, 1.0, 1.25};
  // Bars per configuration in the order rear, central, front.
  for (std::size_t n = 0; n < distances.size(); ++n) {
    const auto& sample = p.samples()[static_cast<std::size_t>(std::lround(distances[n] / 0.05))];
    for (std::size_t a = 0; a < 3; ++a) {
      const std::size_t pod = 2 - a;  // IDL order [front, central, rear]
      const auto& axle = sample.axle_odom_m()[pod];
      const auto& c = ghosts->cylinders()[n * 3 + a];
      EXPECT_LT((At(c.pose()) - Eigen::Vector3d(axle.x(), axle.y(), axle.z())).norm(), 1e-9)
          << "d " << distances[n] << " pod " << pod;
      EXPECT_NEAR(c.size().z(), 2.0 * g.half_track_m + 0.14, 1e-12);  // wheel to wheel
      // The cylinder's axis (its z) is the axle: along the body's y.
      const auto& o = c.pose().orientation();
      const Eigen::Quaterniond q(o.w(), o.x(), o.y(), o.z());
      EXPECT_NEAR(std::abs((q * Eigen::Vector3d::UnitZ()).dot(Eigen::Vector3d::UnitY())), 1.0, 1e-9);
    }
  }
  auto band = [&](std::size_t n, std::size_t a) { return BandOf(ghosts->cylinders()[n * 3 + a].color()); };
  EXPECT_EQ(band(0, 0), Band::kGreen);  // d 0: every pod traced, stability 1
  EXPECT_EQ(band(0, 2), Band::kGreen);
  EXPECT_EQ(band(1, 2), Band::kGrey);  // d 0.25: the front pod on untraced ground
  EXPECT_EQ(band(1, 1), Band::kGreen);
  EXPECT_EQ(band(3, 0), Band::kAmber);  // d 0.75: stability 0.4, the rear pod traced
  EXPECT_EQ(band(3, 1), Band::kGrey);   // ... the central pod beyond the traced 0.6 m
  EXPECT_EQ(band(5, 0), Band::kRed);    // d 1.25: stability 0.1
  // The chain through the axles: rear -> central -> front, coloured by the central pod.
  ASSERT_EQ(ghosts->lines()[0].points().size(), 3u);
  EXPECT_NEAR(ghosts->lines()[0].points()[0].x(), 1.5 - 0.55, 1e-9);
  EXPECT_EQ(BandOf(ghosts->lines()[5].color()), Band::kGrey);
}

// A heading other than +x turns the ghosts: the bars lie across the path.
TEST(ScenePrediction, GhostAxlesFollowThePredictedHeading) {
  SceneBuilder builder;
  builder.SetPrediction(MakePrediction(rover::kPi / 2.0));
  const auto update = builder.Update(StateOf("rover1"));
  const auto* ghosts = Find(update, "prediction_ghosts");
  ASSERT_NE(ghosts, nullptr);
  ASSERT_GE(ghosts->cylinders().size(), 3u);
  const auto& o = ghosts->cylinders()[0].pose().orientation();
  const Eigen::Quaterniond q(o.w(), o.x(), o.y(), o.z());
  // Heading +y: the body's y (the axle) is the odometry frame's x.
  EXPECT_NEAR(std::abs((q * Eigen::Vector3d::UnitZ()).dot(Eigen::Vector3d::UnitX())), 1.0, 1e-9);
  // The rear axle is behind the central one along +y.
  EXPECT_LT(At(ghosts->cylinders()[0].pose()).y(), At(ghosts->cylinders()[1].pose()).y());
}

// The command's path at its poses, on the ground predicted under the central axle.
TEST(ScenePrediction, PathFollowsThePosesOnThePredictedGround) {
  SceneBuilder builder;
  const auto p = MakePrediction();
  builder.SetPrediction(p);
  const auto update = builder.Update(StateOf("rover1"));
  const auto* path = Find(update, "prediction_path");
  ASSERT_NE(path, nullptr);
  ASSERT_EQ(path->lines().size(), 1u);
  const auto& line = path->lines()[0];
  EXPECT_EQ(line.type(), foxglove::LineType::LINE_STRIP);
  ASSERT_EQ(line.points().size(), 21u);
  const model::Geometry g;
  for (std::size_t i = 0; i < 21; ++i) {
    EXPECT_NEAR(line.points()[i].x(), p.path()[i].x_m(), 1e-12);
    EXPECT_NEAR(line.points()[i].y(), p.path()[i].y_m(), 1e-12);
  }
  // Travel 0: flat ground; travel 0.75 m: up on the step (the samples' axle heights).
  EXPECT_NEAR(line.points()[0].z(), kAxleZ - g.wheel_radius_m + 0.02, 1e-9);
  EXPECT_NEAR(line.points()[15].z(), kAxleZ + kStepZ - g.wheel_radius_m + 0.02, 1e-9);
  // Between the samples at 0.45 and 0.50 m the height is interpolated.
  EXPECT_GT(line.points()[9].z(), line.points()[0].z() - 1e-9);
}

TEST(ScenePrediction, RiserMarkerNamesThePodHeightAndMargin) {
  SceneBuilder builder;
  builder.SetPrediction(MakePrediction());
  const auto update = builder.Update(StateOf("rover1"));
  const auto* risers = Find(update, "prediction_risers");
  ASSERT_NE(risers, nullptr);
  ASSERT_EQ(risers->cubes().size(), 1u);
  ASSERT_EQ(risers->texts().size(), 1u);
  EXPECT_EQ(risers->texts()[0].text(), "rear +0.30 m: margin 0.80");
  EXPECT_EQ(BandOf(risers->cubes()[0].color()), Band::kRed);  // not climbable
  // The rear axle after 1.0 m of travel is at x = 1.5 + 1.0 - 0.55; the riser's foot a
  // wheel radius ahead of it.
  const model::Geometry g;
  EXPECT_NEAR(risers->cubes()[0].pose().position().x(), 1.5 + 1.0 - 0.55 + g.wheel_radius_m, 1e-9);
}

// No prediction, an invalid one, another vehicle's or an old one: the three entities
// are sent empty, so a panel clears the ghosts it showed.
TEST(ScenePrediction, NothingToDrawClearsTheEntities) {
  auto expect_cleared = [](const foxglove::SceneUpdate& u, const char* why) {
    for (const char* id : {"prediction_ghosts", "prediction_path", "prediction_risers"}) {
      const auto* e = Find(u, id);
      ASSERT_NE(e, nullptr) << id << " " << why;
      EXPECT_TRUE(e->cylinders().empty() && e->lines().empty() && e->cubes().empty() && e->texts().empty())
          << id << " " << why;
    }
  };
  SceneBuilder builder;
  expect_cleared(builder.Update(StateOf("rover1")), "none yet");
  auto p = MakePrediction();
  builder.SetPrediction(p);
  ASSERT_FALSE(Find(builder.Update(StateOf("rover1")), "prediction_ghosts")->cylinders().empty());
  expect_cleared(builder.Update(StateOf("rover2")), "another vehicle");
  p.valid(false);
  builder.SetPrediction(p);
  expect_cleared(builder.Update(StateOf("rover1")), "invalid");
  p.valid(true);
  p.stamp_ns(State().stamp_ns() - 1'500'000'000);
  builder.SetPrediction(p);
  expect_cleared(builder.Update(StateOf("rover1")), "1.5 s old");
}

}  // namespace
}  // namespace rover::scene
