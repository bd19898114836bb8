#include "rover/scene/scene.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "rover/model/screws.hpp"
#include "rover/common/units.hpp"
#include "primitives.hpp"

namespace rover::scene {
namespace {
using namespace detail;  // the internal helpers (primitives.hpp), unqualified

constexpr std::array<const char*, 3> kPodNames{"central", "front", "rear"};  // model pod index j

Eigen::Vector3d FromMsg(const rover::msg::Vector3& v, const Eigen::Vector3d& fallback) {
  if (!std::isfinite(v.x()) || !std::isfinite(v.y()) || !std::isfinite(v.z())) return fallback;
  return {v.x(), v.y(), v.z()};
}

model::Configuration ConfigurationOf(const rover::msg::VehicleState& state) {
  model::Configuration c;
  c.front = {Finite(state.front().alpha_rad()), Finite(state.front().beta_rad()),
             Finite(state.front().gamma_rad())};
  c.rear = {Finite(state.rear().alpha_rad()), Finite(state.rear().beta_rad()),
            Finite(state.rear().gamma_rad())};
  c.gamma0_rad = Finite(state.gamma0_rad());
  return c;
}

Eigen::Isometry3d ToIsometry(const model::RigidTransform& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = X.rotation();
  out.translation() = X.translation();
  return out;
}

// The axle midpoint C_j in the pod frame.
Eigen::Vector3d AxleInPod(const model::Geometry& g, int pod) {
  return pod == model::kCentralPod ? g.p_OC0_B : g.end_pod(pod).p_JC_P;
}

foxglove::FrameTransform Transform(const foxglove::Time& t, const std::string& parent,
                                   const std::string& child, const Eigen::Isometry3d& X) {
  foxglove::FrameTransform tf;
  tf.timestamp(t);
  tf.parent_frame_id(parent);
  tf.child_frame_id(child);
  tf.translation(Vec(X.translation()));
  tf.rotation(Quat(Eigen::Quaterniond(X.linear()).normalized()));
  return tf;
}

// Orientation whose x, y, z axes are the ellipsoid's principal axes (columns of a
// column-major 3x3), made right-handed; nullopt-like false for a degenerate basis.

bool AxesQuaternion(const std::array<double, 9>& axes_col_major, Eigen::Quaterniond* q) {
  Eigen::Matrix3d A;
  for (int k = 0; k < 3; ++k) {
    for (int r = 0; r < 3; ++r) {
      const double v = axes_col_major[static_cast<std::size_t>(3 * k + r)];
      if (!std::isfinite(v)) return false;
      A(r, k) = v;
    }
  }
  if (A.determinant() < 0.0) A.col(2) = -A.col(2);
  // Nearest rotation (the axes are unit and orthogonal up to rounding).
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
  if (!std::isfinite(R.sum()) || R.determinant() < 0.5) return false;
  *q = Eigen::Quaterniond(R).normalized();
  return true;
}

const char* WheelSide(int side) { return side == 0 ? "right" : "left"; }

/// The central body, the three pod links, the six wheels and the contact frames,
/// each in its own frame (SceneBuilder::Transforms places them).
void AppendRover(const model::Geometry& geometry, const foxglove::Time& t,
                 std::vector<foxglove::SceneEntity>* entities) {
  const double R = geometry.wheel_radius_m;
  const double d = geometry.half_track_m;
  {  // the central body
    auto e = Entity(t, "body", "body");
    foxglove::CubePrimitive cube;
    cube.pose(Pose({0.0, 0.0, 0.06}));
    cube.size(Vec({0.5, 2.0 * d - 0.2, 0.22}));
    cube.color(Rgba(0.55, 0.58, 0.62, 0.9));
    e.cubes().push_back(cube);
    entities->push_back(std::move(e));
  }
  const Eigen::Quaterniond wheel_axis_y(
      Eigen::AngleAxisd(rover::kPi / 2.0, Eigen::Vector3d::UnitX()));  // cylinder z -> y
  const Eigen::Quaterniond x_to_z(Eigen::AngleAxisd(-rover::kPi / 2.0, Eigen::Vector3d::UnitY()));
  for (int pod = 0; pod < 3; ++pod) {
    const std::string name = kPodNames[static_cast<std::size_t>(pod)];
    const Eigen::Vector3d C = AxleInPod(geometry, pod);
    {  // the pod link: pivot (or O) to the axle, and the axle between the wheels
      auto e = Entity(t, "pod_" + name, "pod_" + name);
      foxglove::LinePrimitive line;
      line.type(foxglove::LineType::LINE_LIST);
      line.pose(Pose(Eigen::Vector3d::Zero()));
      line.thickness(0.06);
      line.scale_invariant(false);
      line.points({Point(Eigen::Vector3d::Zero()), Point(C), Point(C - Eigen::Vector3d(0, d, 0)),
                   Point(C + Eigen::Vector3d(0, d, 0))});
      line.color(Rgba(0.25, 0.35, 0.8, 1.0));
      e.lines().push_back(line);
      entities->push_back(std::move(e));
    }
    for (int side = 0; side < 2; ++side) {  // wheels in their own frames
      const std::string wheel = std::string("wheel_") + name + "_" + WheelSide(side);
      auto e = Entity(t, wheel, wheel);
      foxglove::CylinderPrimitive cyl;
      cyl.pose(Pose(Eigen::Vector3d::Zero(), wheel_axis_y));
      cyl.size(Vec({2.0 * R, 2.0 * R, 0.14}));
      cyl.bottom_scale(1.0);
      cyl.top_scale(1.0);
      cyl.color(Rgba(0.12, 0.12, 0.12, 0.95));
      e.cylinders().push_back(cyl);
      entities->push_back(std::move(e));
    }
    {  // the contact frame K at the contact point G: x_K (red) and z_K (blue)
      auto e = Entity(t, "contact_" + name, "contact_" + name);
      const Eigen::Vector3d G(0.0, 0.0, -R);
      for (int axis = 0; axis < 2; ++axis) {
        foxglove::ArrowPrimitive arrow;
        arrow.pose(Pose(G, axis == 0 ? Eigen::Quaterniond::Identity() : x_to_z));
        arrow.shaft_length(0.3);
        arrow.shaft_diameter(0.03);
        arrow.head_length(0.08);
        arrow.head_diameter(0.07);
        arrow.color(axis == 0 ? Rgba(0.9, 0.15, 0.15, 1.0) : Rgba(0.15, 0.3, 0.95, 1.0));
        e.arrows().push_back(arrow);
      }
      entities->push_back(std::move(e));
    }
  }
}

}  // namespace

model::Geometry GeometryFromDescription(const rover::msg::VehicleDescription& d) {
  model::Geometry g;
  if (std::isfinite(d.wheel_radius_m()) && d.wheel_radius_m() > 0.0) g.wheel_radius_m = d.wheel_radius_m();
  if (std::isfinite(d.half_track_m()) && d.half_track_m() > 0.0) g.half_track_m = d.half_track_m();
  g.p_OC0_B = FromMsg(d.central_axle_b_m(), g.p_OC0_B);
  g.front.p_OJ_B = FromMsg(d.front().pivot_b_m(), g.front.p_OJ_B);
  g.front.p_JC_P = FromMsg(d.front().axle_pod_m(), g.front.p_JC_P);
  g.rear.p_OJ_B = FromMsg(d.rear().pivot_b_m(), g.rear.p_OJ_B);
  g.rear.p_JC_P = FromMsg(d.rear().axle_pod_m(), g.rear.p_JC_P);
  return g;
}

foxglove::RgbaColor TractionColor(double climb_margin, double sigma, double sigma_max,
                                  const SceneOptions& o) {
  const double strength =
      (std::isfinite(sigma) && sigma_max > 0.0) ? std::clamp(sigma / sigma_max, 0.0, 1.0) : 0.0;
  const double alpha = 0.25 + 0.5 * strength;
  if (!std::isfinite(climb_margin)) return Rgba(0.6, 0.6, 0.6, alpha);
  const double span = std::max(o.margin_green - o.margin_red, 1e-9);
  const double t = std::clamp((climb_margin - o.margin_red) / span, 0.0, 1.0);
  // red -> yellow -> green
  const double r = t < 0.5 ? 1.0 : 2.0 * (1.0 - t);
  const double g = t < 0.5 ? 2.0 * t : 1.0;
  return Rgba(r, g, 0.1, alpha);
}

void SceneBuilder::SetDescription(const rover::msg::VehicleDescription& description) {
  description_ = description;
  geometry_ = GeometryFromDescription(description);
  has_description_ = true;
}

foxglove::FrameTransforms SceneBuilder::Transforms(const rover::msg::VehicleState& state) const {
  const foxglove::Time t = ToTime(state.stamp_ns());
  const model::Configuration c = ConfigurationOf(state);
  std::vector<foxglove::FrameTransform> list;
  list.reserve(13);

  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = FromMsg(state.position_w_m(), Eigen::Vector3d::Zero());
  const auto& o = state.orientation_wb();
  Eigen::Quaterniond q_WB(o.w(), o.x(), o.y(), o.z());
  if (!std::isfinite(q_WB.coeffs().sum()) || q_WB.norm() < 1e-6) q_WB = Eigen::Quaterniond::Identity();
  X_WB.linear() = q_WB.normalized().toRotationMatrix();
  list.push_back(Transform(t, options_.world_frame, "body", X_WB));

  for (int pod = 0; pod < 3; ++pod) {
    const std::string name = kPodNames[static_cast<std::size_t>(pod)];
    const std::string pod_frame = "pod_" + name;
    const Eigen::Isometry3d X_BP = ToIsometry(model::PodFrameInBody(geometry_, c, pod));
    list.push_back(Transform(t, "body", pod_frame, X_BP));
    const Eigen::Vector3d C = AxleInPod(geometry_, pod);
    for (int side = 0; side < 2; ++side) {
      Eigen::Isometry3d X_PW = Eigen::Isometry3d::Identity();
      X_PW.translation() =
          C + Eigen::Vector3d(0.0, side == 0 ? -geometry_.half_track_m : geometry_.half_track_m, 0.0);
      list.push_back(Transform(t, pod_frame, "wheel_" + name + "_" + WheelSide(side), X_PW));
    }
    // K from the model, expressed in the pod frame.
    const model::PodFrames f = model::ComputePodFrames(geometry_, c, pod);
    list.push_back(Transform(t, pod_frame, "contact_" + name, X_BP.inverse() * ToIsometry(f.X_BK)));
  }
  foxglove::FrameTransforms out;
  out.transforms(std::move(list));
  return out;
}

foxglove::SceneUpdate SceneBuilder::Update(const rover::msg::VehicleState& state) {
  const foxglove::Time t = ToTime(state.stamp_ns());
  std::vector<foxglove::SceneEntity> entities;
  AppendRover(geometry_, t, &entities);
  AppendTerrain(t, &entities);
  AppendTraction(state, t, &entities);
  AppendPrediction(state, t, &entities);
  foxglove::SceneUpdate update;
  update.entities(std::move(entities));
  return update;
}

/// The sagittal terrain profile, under both tracks (the courses are extruded across y).
void SceneBuilder::AppendTerrain(const foxglove::Time& t,
                                 std::vector<foxglove::SceneEntity>* entities) const {
  const double d = geometry_.half_track_m;
  if (has_description_ && !description_.terrain_x_m().empty() &&
      description_.terrain_x_m().size() == description_.terrain_z_m().size()) {
    auto e = Entity(t, options_.world_frame, "terrain");
    for (const double y : {d, -d}) {
      foxglove::LinePrimitive line;
      line.type(foxglove::LineType::LINE_STRIP);
      line.pose(Pose(Eigen::Vector3d::Zero()));
      line.thickness(0.03);
      line.scale_invariant(false);
      std::vector<foxglove::Point3> points;
      for (std::size_t i = 0; i < description_.terrain_x_m().size(); ++i) {
        const double x = description_.terrain_x_m()[i];
        const double z = description_.terrain_z_m()[i];
        if (std::isfinite(x) && std::isfinite(z)) points.push_back(Point({x, y, z}));
      }
      line.points(std::move(points));
      line.color(Rgba(0.45, 0.32, 0.18, 1.0));
      e.lines().push_back(std::move(line));
    }
    entities->push_back(std::move(e));
  }
}

/// The force and moment traction ellipsoids in B, coloured by the climb margin, and
/// their label. Tracks the largest sigma and sigma_c seen for the colour scale.
void SceneBuilder::AppendTraction(const rover::msg::VehicleState& state, const foxglove::Time& t,
                                  std::vector<foxglove::SceneEntity>* entities) {
  const auto& tr = state.traction();
  if (std::isfinite(state.sigma())) sigma_max_ = std::max(sigma_max_, state.sigma());
  if (std::isfinite(state.sigma_c())) sigma_c_max_ = std::max(sigma_c_max_, state.sigma_c());
  const auto add_ellipsoid = [&](const char* id, const std::array<double, 3>& semi,
                                 const std::array<double, 9>& axes, double scale, double height, double index,
                                 double index_max) {
    auto e = Entity(t, "body", id);
    Eigen::Quaterniond q;
    const bool finite = std::isfinite(semi[0]) && std::isfinite(semi[1]) && std::isfinite(semi[2]);
    if (finite && AxesQuaternion(axes, &q)) {
      foxglove::SpherePrimitive s;
      s.pose(Pose({0.0, 0.0, height}, q));
      // Foxglove's sphere size is the diameter along each of its pose's axes.
      s.size(Vec({std::max(2.0 * semi[0] * scale, 0.005), std::max(2.0 * semi[1] * scale, 0.005),
                  std::max(2.0 * semi[2] * scale, 0.005)}));
      s.color(TractionColor(state.climb_margin(), index, index_max, options_));
      e.spheres().push_back(s);
    }
    entities->push_back(std::move(e));  // empty when there is nothing to draw: clears the last one
  };
  add_ellipsoid("traction_force", tr.force_semi_axes_n(), tr.force_axes_b(), options_.force_scale_m_per_n,
                options_.force_ellipsoid_height_m, state.sigma(), sigma_max_);
  add_ellipsoid("traction_moment", tr.moment_semi_axes_nm(), tr.moment_axes_b(),
                options_.moment_scale_m_per_nm, options_.moment_ellipsoid_height_m, state.sigma_c(),
                sigma_c_max_);
  {
    auto e = Entity(t, "body", "traction_label");
    foxglove::TextPrimitive text;
    text.pose(Pose({0.0, 0.0, options_.moment_ellipsoid_height_m + 0.6}));
    text.billboard(true);
    text.font_size(14.0);
    text.scale_invariant(true);
    text.color(Rgba(1.0, 1.0, 1.0, 1.0));
    char buf[160];
    std::snprintf(buf, sizeof(buf), "sigma %.3g  sigma_c %.3f  climb margin %.2f", state.sigma(),
                  state.sigma_c(), state.climb_margin());
    text.text(buf);
    e.texts().push_back(text);
    entities->push_back(std::move(e));
  }
}

}  // namespace rover::scene
