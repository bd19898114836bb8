// rt/rover/prediction as scene entities: the predicted axle poses as ghosts, the
// command's path and the risers ahead (docs/LIVE.md "The prediction in the scene").
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "primitives.hpp"
#include "rover/common/units.hpp"
#include "rover/scene/scene.hpp"

namespace rover::scene {
namespace {
using namespace detail;  // the internal helpers (primitives.hpp), unqualified

// The prediction's per-pod arrays are [front, central, rear]; risers name the model's
// pod index (0 central, 2 rear).
constexpr std::size_t kFront = 0;
constexpr std::size_t kCentral = 1;
constexpr std::size_t kRear = 2;
constexpr double kWheelWidthM = 0.14;         ///< as the rover's own wheels (AppendRover)
constexpr double kGhostAxleDiameterM = 0.12;  ///< a ghost axle bar's thickness
constexpr double kPathLiftM = 0.02;           ///< the path just above the ground, not in it

bool Finite3(const rover::msg::Vector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

Eigen::Vector3d ToEigen(const rover::msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

/// The heading of a predicted configuration in the odometry plane: from the rear axle
/// to the front one (the predictor places them on the path the body follows), else
/// the path's first yaw.
double SampleYaw(const rover::msg::PredictedConfiguration& s, const rover::msg::Prediction& p) {
  const auto& f = s.axle_odom_m()[kFront];
  const auto& r = s.axle_odom_m()[kRear];
  const double dx = f.x() - r.x();
  const double dy = f.y() - r.y();
  if (std::isfinite(dx) && std::isfinite(dy) && std::hypot(dx, dy) > 1e-6) return std::atan2(dy, dx);
  return p.path().empty() ? 0.0 : Finite(p.path()[0].yaw_rad());
}

/// The central axle's predicted height after `travel_m` (linear between samples, held
/// beyond them); NaN without a placed sample.
double CentralAxleZ(const rover::msg::Prediction& p, double travel_m) {
  double z = std::nan("");
  double d_prev = 0.0;
  for (const auto& s : p.samples()) {
    if (!s.placed() || !Finite3(s.axle_odom_m()[kCentral]) || !std::isfinite(s.distance_m())) continue;
    const double zs = s.axle_odom_m()[kCentral].z();
    if (std::isnan(z) || s.distance_m() <= travel_m) {
      z = zs;
      d_prev = s.distance_m();
      continue;
    }
    const double span = s.distance_m() - d_prev;
    return span > 1e-9 ? z + (zs - z) * std::clamp((travel_m - d_prev) / span, 0.0, 1.0) : zs;
  }
  return z;
}

/// The predicted configuration nearest `distance_m` of travel (placed only), or null.
const rover::msg::PredictedConfiguration* NearestSample(const rover::msg::Prediction& p, double distance_m) {
  const rover::msg::PredictedConfiguration* best = nullptr;
  for (const auto& s : p.samples()) {
    if (!s.placed() || !std::isfinite(s.distance_m())) continue;
    if (best == nullptr || std::abs(s.distance_m() - distance_m) < std::abs(best->distance_m() - distance_m))
      best = &s;
  }
  return best;
}

}  // namespace

foxglove::RgbaColor GhostColor(double stability, bool known, const rover::msg::Prediction& p,
                               const SceneOptions& o) {
  const double a = o.ghost_alpha;
  if (!known || !std::isfinite(stability)) return Rgba(0.55, 0.55, 0.55, a);
  if (stability < p.stability_critical()) return Rgba(0.9, 0.12, 0.1, a);
  if (stability < p.stability_warn()) return Rgba(1.0, 0.7, 0.0, a);
  return Rgba(0.15, 0.8, 0.25, a);
}

void SceneBuilder::SetPrediction(const rover::msg::Prediction& prediction) {
  prediction_ = prediction;
  has_prediction_ = true;
}

void SceneBuilder::AppendPrediction(const rover::msg::VehicleState& state, const foxglove::Time& t,
                                    std::vector<foxglove::SceneEntity>* entities) const {
  const double age_s = 1e-9 * static_cast<double>(state.stamp_ns() - prediction_.stamp_ns());
  // Only the prediction of the vehicle whose state this is (both are keyed by vehicle_id).
  if (has_prediction_ && prediction_.valid() && prediction_.vehicle_id() == state.vehicle_id() &&
      age_s <= options_.prediction_max_age_s) {
    entities->push_back(Ghosts(prediction_, t));
    entities->push_back(Path(prediction_, t));
    entities->push_back(Risers(prediction_, t));
    return;
  }
  // The same ids, empty: they replace (clear) what the last valid prediction drew.
  for (const char* id : {"prediction_ghosts", "prediction_path", "prediction_risers"})
    entities->push_back(Entity(t, options_.world_frame, id));
}

/// Every ghost_every_m of travel: each axle as a translucent bar across the track
/// (wheel to wheel, turned by the heading and the predicted body roll) and a line
/// through the three axles, each pod coloured by the sample's stability, grey on
/// untraced ground. Bars rather than whole wheels: the configurations are closer
/// together than a wheel's diameter, and overlapping ghost wheels read as a tube.
foxglove::SceneEntity SceneBuilder::Ghosts(const rover::msg::Prediction& p, const foxglove::Time& t) const {
  auto e = Entity(t, options_.world_frame, "prediction_ghosts");
  const double track_m = 2.0 * geometry_.half_track_m + kWheelWidthM;
  const double every = std::max(options_.ghost_every_m, 0.01);
  double next_m = 0.0;
  for (const auto& s : p.samples()) {
    if (!std::isfinite(s.distance_m()) || s.distance_m() < next_m - 1e-6) continue;
    next_m = s.distance_m() + every;
    if (!s.placed()) continue;
    const Eigen::Quaterniond q_yaw_roll(
        Eigen::AngleAxisd(SampleYaw(s, p), Eigen::Vector3d::UnitZ()) *
        Eigen::AngleAxisd(Finite(s.body_roll_rad()), Eigen::Vector3d::UnitX()));
    // A cylinder's axis is its z: turned onto the body's y, the axle.
    const Eigen::Quaterniond q_axle =
        q_yaw_roll * Eigen::Quaterniond(Eigen::AngleAxisd(rover::kPi / 2.0, Eigen::Vector3d::UnitX()));
    foxglove::LinePrimitive chain;
    chain.type(foxglove::LineType::LINE_STRIP);
    chain.pose(Pose(Eigen::Vector3d::Zero()));
    chain.thickness(0.04);
    chain.scale_invariant(false);
    chain.color(GhostColor(s.stability(), s.known()[kCentral], p, options_));
    std::vector<foxglove::Point3> points;
    for (const std::size_t pod : {kRear, kCentral, kFront}) {
      if (!Finite3(s.axle_odom_m()[pod])) continue;
      const Eigen::Vector3d axle = ToEigen(s.axle_odom_m()[pod]);
      points.push_back(Point(axle));
      foxglove::CylinderPrimitive bar;
      bar.pose(Pose(axle, q_axle));
      bar.size(Vec({kGhostAxleDiameterM, kGhostAxleDiameterM, track_m}));
      bar.bottom_scale(1.0);
      bar.top_scale(1.0);
      bar.color(GhostColor(s.stability(), s.known()[pod], p, options_));
      e.cylinders().push_back(bar);
    }
    chain.points(std::move(points));
    if (chain.points().size() >= 2) e.lines().push_back(std::move(chain));
  }
  return e;
}

/// The command's body path (x, y in the odometry frame), lifted onto the ground the
/// central axle is predicted to roll over at the same travel.
foxglove::SceneEntity SceneBuilder::Path(const rover::msg::Prediction& p, const foxglove::Time& t) const {
  auto e = Entity(t, options_.world_frame, "prediction_path");
  foxglove::LinePrimitive line;
  line.type(foxglove::LineType::LINE_STRIP);
  line.pose(Pose(Eigen::Vector3d::Zero()));
  line.thickness(0.025);
  line.scale_invariant(false);
  line.color(Rgba(0.2, 0.75, 1.0, 0.9));
  std::vector<foxglove::Point3> points;
  double travel_m = 0.0;
  const rover::msg::PathPose* prev = nullptr;
  for (const auto& pose : p.path()) {
    if (!std::isfinite(pose.x_m()) || !std::isfinite(pose.y_m())) continue;
    if (prev != nullptr) travel_m += std::hypot(pose.x_m() - prev->x_m(), pose.y_m() - prev->y_m());
    prev = &pose;
    const double z = CentralAxleZ(p, travel_m) - geometry_.wheel_radius_m + kPathLiftM;
    points.push_back(Point({pose.x_m(), pose.y_m(), std::isfinite(z) ? z : 0.0}));
  }
  line.points(std::move(points));
  if (line.points().size() >= 2) e.lines().push_back(std::move(line));
  return e;
}

/// Per riser: a thin post at the pod's predicted axle where it meets the riser (green
/// climbable, red not) and a label with the pod, the height and the climb margin.
foxglove::SceneEntity SceneBuilder::Risers(const rover::msg::Prediction& p, const foxglove::Time& t) const {
  auto e = Entity(t, options_.world_frame, "prediction_risers");
  const double R = geometry_.wheel_radius_m;
  for (const auto& r : p.risers()) {
    const std::size_t pod = r.pod() == 2 ? kRear : kCentral;
    const auto* s = NearestSample(p, r.distance_m());
    if (s == nullptr || !Finite3(s->axle_odom_m()[pod]) || !std::isfinite(r.height_m())) continue;
    const double yaw = SampleYaw(*s, p);
    // The riser's foot: a wheel radius ahead of the axle that meets it.
    const Eigen::Vector3d foot =
        ToEigen(s->axle_odom_m()[pod]) + Eigen::Vector3d(R * std::cos(yaw), R * std::sin(yaw), -R);
    const foxglove::RgbaColor colour = r.climbable() ? Rgba(0.15, 0.8, 0.25, 0.9) : Rgba(0.9, 0.12, 0.1, 0.9);
    const double post_m = std::max(std::abs(r.height_m()), 0.05) + 0.3;
    foxglove::CubePrimitive post;
    post.pose(Pose(foot + Eigen::Vector3d(0.0, 0.0, 0.5 * post_m),
                   Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()))));
    post.size(Vec({0.02, 2.0 * geometry_.half_track_m + kWheelWidthM, post_m}));
    post.color(colour);
    e.cubes().push_back(post);
    foxglove::TextPrimitive text;
    text.pose(Pose(foot + Eigen::Vector3d(0.0, 0.0, post_m + 0.1)));
    text.billboard(true);
    text.font_size(13.0);
    text.scale_invariant(true);
    text.color(colour);
    char buf[96];
    std::snprintf(buf, sizeof(buf), "%s %+.2f m%s: margin %.2f", r.pod() == 2 ? "rear" : "central",
                  r.height_m(), r.complete() ? "" : " (so far)", r.climb_margin());
    text.text(buf);
    e.texts().push_back(text);
  }
  return e;
}

}  // namespace rover::scene
