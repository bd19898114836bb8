// The margin predictor (docs/ASSIST.md "The predictor").
#include "rover/assist/predictor.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sagittal.hpp"

namespace rover::assist {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The path continues this far past either end of the memory, straight.
constexpr double kExtensionM = 3.0;
// The path's direction at a point: over this much of it on either side.
constexpr double kTangentHalfM = 0.02;
// A riser ends where its path flattens below this elevation (the arc over the edge).
constexpr double kRiserEndRad = 0.17;  // 10 deg
// A riser stays ahead of a pod until the pod's axle is this far past its foot [m]: a
// pod stopped at the foot of one it cannot climb keeps its verdict (and its stop).
constexpr double kPastFootM = 0.02;
// How far past the traced end a riser's top is taken to continue for the rear pod's
// contact configuration [m] (about a pod's length).
constexpr double kTopContinuesM = 0.5;

double Elevation(const Eigen::Vector2d& d) { return std::atan2(d.y(), d.x()); }

double SagittalLength(const Eigen::Vector3d& v) { return std::hypot(v.x(), v.z()); }

}  // namespace

Predictor::Predictor(const model::Geometry& geometry, PredictorOptions options)
    : g_(geometry), options_(options) {
  // The measure on flat ground, every axle at its flat place: the scale of `stability`.
  PredictedSample flat;
  const SagittalPose pose = PoseFromPitches(g_, 0.0, 0.0, 0.0);
  for (std::size_t j = 0; j < 3; ++j) flat.axle_m[j] = pose.axle_m[j];
  n_ = 0;
  Score(0.0, 0.0, &flat);
  flat_measure_ = flat.stability > 0.0 ? flat.stability : 1.0;
}

void Predictor::BuildPath(const TerrainMemory& memory) {
  n_ = memory.size();
  double arc = 0.0;
  first_known_ = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    const TerrainPoint& q = memory.point(i);
    p_[i] = Eigen::Vector2d(q.x_m, q.z_m);
    roll_[i] = q.roll_rad;
    if (i > 0) arc += (p_[i] - p_[i - 1]).norm();
    arc_[i] = arc;
    // Ground traced at another heading is not under today's track.
    if (std::abs(WrapRad(q.heading_rad - memory.heading_rad())) > options_.heading_tolerance_rad) {
      first_known_ = i + 1;
    }
  }
  first_known_ = std::min(first_known_, n_ - 1);
}

// A point of the path by arc length, and the index of the segment it is on: the
// segment from vertex i to i + 1; i = first - 1 and i = n - 1 are the straight
// extensions before the first and past the last point.
struct Predictor::Path {
  const Predictor& p;

  [[nodiscard]] std::size_t first() const { return p.first_known_; }
  [[nodiscard]] std::size_t last() const { return p.n_ - 1; }
  // The direction the path leaves its last point in: over its last 5 cm.
  [[nodiscard]] Eigen::Vector2d EndDirection() const {
    std::size_t i = last();
    while (i > first() && p.arc_[last()] - p.arc_[i] < 0.05) --i;
    const Eigen::Vector2d d = p.p_[last()] - p.p_[i];
    return d.norm() > 1e-6 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d::UnitX();
  }
  [[nodiscard]] Eigen::Vector2d StartDirection() const {
    std::size_t i = first();
    while (i < last() && p.arc_[i] - p.arc_[first()] < 0.05) ++i;
    const Eigen::Vector2d d = p.p_[i] - p.p_[first()];
    return d.norm() > 1e-6 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d::UnitX();
  }
  [[nodiscard]] Eigen::Vector2d At(double arc) const {
    const double a0 = p.arc_[first()];
    const double a1 = p.arc_[last()];
    if (arc <= a0) return p.p_[first()] + (arc - a0) * StartDirection();
    if (arc >= a1) return p.p_[last()] + (arc - a1) * EndDirection();
    const auto it = std::upper_bound(p.arc_.begin() + static_cast<long>(first()),
                                     p.arc_.begin() + static_cast<long>(p.n_), arc);
    const auto i = static_cast<std::size_t>(it - p.arc_.begin()) - 1;
    const double len = p.arc_[i + 1] - p.arc_[i];
    const double t = len > 0.0 ? (arc - p.arc_[i]) / len : 0.0;
    return p.p_[i] + t * (p.p_[i + 1] - p.p_[i]);
  }
  [[nodiscard]] Eigen::Vector2d Tangent(double arc) const {
    const Eigen::Vector2d d = At(arc + kTangentHalfM) - At(arc - kTangentHalfM);
    return d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d::UnitX();
  }
  [[nodiscard]] double RollAt(double arc) const {
    if (arc <= p.arc_[first()]) return p.roll_[first()];
    if (arc >= p.arc_[last()]) return p.roll_[last()];
    const auto it = std::lower_bound(p.arc_.begin() + static_cast<long>(first()),
                                     p.arc_.begin() + static_cast<long>(p.n_), arc);
    return p.roll_[static_cast<std::size_t>(it - p.arc_.begin())];
  }
  // Segment k's ends and the arc length at its start (the extensions included).
  void Segment(std::size_t k, bool before, bool after, Eigen::Vector2d* a, Eigen::Vector2d* b,
               double* arc_a) const {
    if (before) {
      *b = p.p_[first()];
      *a = *b - kExtensionM * StartDirection();
      *arc_a = p.arc_[first()] - kExtensionM;
    } else if (after) {
      *a = p.p_[last()];
      *b = *a + kExtensionM * EndDirection();
      *arc_a = p.arc_[last()];
    } else {
      *a = p.p_[k];
      *b = p.p_[k + 1];
      *arc_a = p.arc_[k];
    }
  }
  // The arc length of the point of the path nearest q.
  [[nodiscard]] double Project(const Eigen::Vector2d& q) const {
    double best = kInf;
    double best_arc = p.arc_[last()];
    for (std::size_t k = first(); k + 1 <= p.n_; ++k) {
      Eigen::Vector2d a;
      Eigen::Vector2d b;
      double arc_a = 0.0;
      Segment(k, false, k == last(), &a, &b, &arc_a);
      const Eigen::Vector2d ab = b - a;
      const double t =
          ab.squaredNorm() > 0.0 ? std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
      const double dist = (a + t * ab - q).norm();
      if (dist < best) {
        best = dist;
        best_arc = arc_a + t * ab.norm();
      }
    }
    return best_arc;
  }
  // Where the circle of radius r about c meets the path, on the side `side` of c (+1
  // ahead, -1 behind), nearest the arc length hint: false if it does not.
  bool CircleHit(const Eigen::Vector2d& c, double r, double side, double hint, double* arc) const {
    double best = kInf;
    for (std::size_t k = first(); k <= p.n_; ++k) {
      const bool before = k == p.n_;  // the extension before the first point, last
      const bool after = k == last();
      if (!before && !after && (p.arc_[k + 1] < hint - 0.5 || p.arc_[k] > hint + 0.5)) continue;
      Eigen::Vector2d a;
      Eigen::Vector2d b;
      double arc_a = 0.0;
      Segment(k, before, after, &a, &b, &arc_a);
      const Eigen::Vector2d ab = b - a;
      const Eigen::Vector2d ac = a - c;
      const double qa = ab.squaredNorm();
      const double qb = 2.0 * ac.dot(ab);
      const double qc = ac.squaredNorm() - r * r;
      const double disc = qb * qb - 4.0 * qa * qc;
      if (qa <= 0.0 || disc < 0.0) continue;
      for (const double sgn : {-1.0, 1.0}) {
        const double t = (-qb + sgn * std::sqrt(disc)) / (2.0 * qa);
        if (t < 0.0 || t > 1.0) continue;
        const Eigen::Vector2d hit = a + t * ab;
        if (side * (hit.x() - c.x()) <= 0.0) continue;
        const double hit_arc = arc_a + t * std::sqrt(qa);
        if (std::abs(hit_arc - hint) < best) {
          best = std::abs(hit_arc - hint);
          *arc = hit_arc;
        }
      }
    }
    return best < kInf;
  }
};

bool Predictor::Place(double d, PredictedSample* s, std::array<double, 3>* arc) const {
  const Path path{*this};
  const double theta = body_pitch_rad_;
  (*arc)[0] = arc_now_[0] + d;
  s->distance_m = d;
  s->body_pitch_rad = theta;
  s->axle_m[0] = path.At((*arc)[0]);
  const Eigen::Vector2d O = s->axle_m[0] - Pitched(theta, g_.p_OC0_B);
  const double rolls[3] = {path.RollAt((*arc)[0]), 0.0, 0.0};
  s->body_roll_rad = rolls[0];
  s->config.gamma0_rad = PitchOf(path.Tangent((*arc)[0])) - theta;
  s->pod_placed = {true, false, false};
  for (int j = model::kFrontPod; j <= model::kRearPod; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const model::EndPodGeometry& pod = g_.end_pod(j);
    const Eigen::Vector2d J = O + Pitched(theta, pod.p_OJ_B);
    const double side = pod.p_JC_P.x() >= 0.0 ? 1.0 : -1.0;
    // A pod whose circle misses the path leaves the sample unplaced; the other is still
    // placed (the rear pod's place does not depend on the front pod's).
    if (!path.CircleHit(J, SagittalLength(pod.p_JC_P), side, arc_now_[k] + d, &(*arc)[k])) continue;
    s->pod_placed[k] = true;
    s->axle_m[k] = path.At((*arc)[k]);
    const double pod_pitch =
        PitchOf(s->axle_m[k] - J) - PitchOf(Eigen::Vector2d(pod.p_JC_P.x(), pod.p_JC_P.z()));
    model::EndPodAngles& a = s->config.end_pod(j);
    a.alpha_rad = WrapRad(pod_pitch - theta);
    a.beta_rad = path.RollAt((*arc)[k]) - rolls[0];
    a.gamma_rad = WrapRad(PitchOf(path.Tangent((*arc)[k])) - pod_pitch);
  }
  const double lo = arc_[first_known_] - 1e-6;
  const double hi = arc_[n_ - 1] + 1e-6;
  for (std::size_t j = 0; j < 3; ++j) s->known[j] = (*arc)[j] >= lo && (*arc)[j] <= hi;
  // An end pod's place follows from the body's, which the central axle's ground sets.
  s->known[1] = s->known[1] && s->known[0];
  s->known[2] = s->known[2] && s->known[0];
  return s->pod_placed[1] && s->pod_placed[2];
}

void Predictor::Score(double vx_mps, double wz_radps, PredictedSample* s) const {
  const model::ReciprocalSystem rs = model::ComputeReciprocalSystem(g_, s->config);
  const model::TractionResult tr = model::Traction(g_, rs, s->config, g_.wheel_torque_limit_nm);
  s->sigma = tr.sigma;
  s->sigma_c = tr.sigma_c;
  const model::Twist cmd(Eigen::Vector3d(0.0, 0.0, wz_radps), Eigen::Vector3d(vx_mps, 0.0, 0.0));
  const model::InverseResult inv =
      model::InverseVelocity(g_, rs, model::AlongCentralGround(s->config, cmd), g_.wheel_rate_limit_radps);
  s->wheel_demand_radps = inv.wheel_rates_radps.cwiseAbs().maxCoeff() / std::max(inv.saturation_scale, 1e-9);
  s->saturates = inv.saturated;
  // Tip-over: each pod's contact frame normal to the path under it, turned by the
  // predicted roll.
  std::array<Eigen::Vector3d, 3> p_C{};
  std::array<Eigen::Matrix3d, 3> R_K{};
  const double pitch[3] = {s->config.gamma0_rad + s->body_pitch_rad,
                           s->config.front.gamma_rad + s->config.front.alpha_rad + s->body_pitch_rad,
                           s->config.rear.gamma_rad + s->config.rear.alpha_rad + s->body_pitch_rad};
  const double roll[3] = {s->body_roll_rad, s->body_roll_rad + s->config.front.beta_rad,
                          s->body_roll_rad + s->config.rear.beta_rad};
  for (std::size_t j = 0; j < 3; ++j) {
    R_K[j] = (Eigen::AngleAxisd(pitch[j], Eigen::Vector3d::UnitY()) *
              Eigen::AngleAxisd(roll[j], Eigen::Vector3d::UnitX()))
                 .toRotationMatrix();
    p_C[j] = Eigen::Vector3d(s->axle_m[j].x(), 0.0, s->axle_m[j].y());
  }
  const ForceAngleResult fa = RoverForceAngle(g_, p_C, R_K);
  s->stability = fa.valid ? fa.measure / flat_measure_ : 0.0;
  s->tip_angle_rad = fa.valid ? fa.angle_rad : 0.0;
}

model::ClimbCheck Predictor::ClimbAt(const SagittalPose& pose, int pod, double height_m) const {
  const auto k = static_cast<std::size_t>(pod);
  const Eigen::Vector2d axle = pose.axle_m[k] - pose.pivot_m[k];
  model::ClimbCheck c = model::PodClimb(g_, axle.x(), axle.y(), height_m, model::PodClimbLoads(g_, pod));
  c.margin = std::min(c.margin, kMaxClimbMargin);
  // Eq. 11 holds on a face at least R high; an edge below the axle lifts the wheel by
  // itself (the simulator's rule too, docs/TERRAIN.md): only a face stops a pod.
  c.climbable = c.climbable || !c.eq11_valid;
  return c;
}

void Predictor::FindRisers(double speed_mps) {
  out_.n_risers = 0;
  const std::size_t start = first_known_;
  for (std::size_t i = start; i + 1 < n_ && out_.n_risers < kMaxRisers;) {
    const double e = Elevation(p_[i + 1] - p_[i]);
    if (std::abs(e) <= options_.riser_elevation_rad) {
      ++i;
      continue;
    }
    // The steep run, then the arc over the edge while the path still climbs (falls).
    const double sign = e > 0.0 ? 1.0 : -1.0;
    std::size_t end = i + 1;
    while (end + 1 < n_ && sign * Elevation(p_[end + 1] - p_[end]) > kRiserEndRad) ++end;
    const double height = p_[end].y() - p_[i].y();
    const bool complete = end + 1 < n_;
    if (std::abs(height) >= options_.riser_min_height_m) {
      for (const int pod : {model::kCentralPod, model::kRearPod}) {
        const auto k = static_cast<std::size_t>(pod);
        if (arc_now_[k] > arc_[i] + kPastFootM || out_.n_risers >= kMaxRisers) continue;
        RiserAhead& r = out_.risers[out_.n_risers++];
        r = RiserAhead{};
        r.pod = pod;
        r.height_m = height;
        r.complete = complete;
        r.x_m = p_[i].x();
        r.distance_m = arc_[i] - arc_now_[k];
        r.time_s = speed_mps >= options_.min_speed_mps ? r.distance_m / speed_mps : kInf;
        // The configuration when that axle reaches the riser's foot: the central axle's
        // travel that brings it there (the axles' travels differ on uneven ground).
        PredictedSample at;
        std::array<double, 3> arcs{};
        double d = r.distance_m;
        for (int it = 0; it < 4; ++it) {
          (void)Place(d, &at, &arcs);
          r.placed = at.pod_placed[k];
          if (!r.placed) break;
          d += arc_[i] - arcs[k];
        }
        // The pod's margin and contact angle depend on its own place and the body's only.
        // The rear pod meets a riser with the central pod on its top, just past the
        // front pod's trace: once the front pod has traced over the top, the top is
        // taken to continue as it began for up to a pod's length.
        const bool top_continues = pod == model::kRearPod && complete && height > 0.0 &&
                                   arcs[0] - arc_[n_ - 1] < kTopContinuesM && arcs[k] >= arc_[first_known_];
        r.known_at_contact = r.placed && (at.known[k] || top_continues);
        if (r.placed) {
          r.config_at_contact = at.config;
          const double pod_pitch = pod == model::kCentralPod
                                       ? at.body_pitch_rad
                                       : at.body_pitch_rad + at.config.end_pod(pod).alpha_rad;
          // The direction the wheel centre takes first: over 1-5 cm past the foot.
          const Path path{*this};
          const Eigen::Vector2d first = path.At(arc_[i] + 0.05) - path.At(arc_[i] + 0.01);
          r.gamma_at_contact_rad = WrapRad(PitchOf(first) - pod_pitch);
          SagittalPose pose;
          const Eigen::Vector2d O = at.axle_m[0] - Pitched(at.body_pitch_rad, g_.p_OC0_B);
          for (std::size_t j = 0; j < 3; ++j) pose.axle_m[j] = at.axle_m[j] - O;
          const SagittalPose pivots = PoseFromPitches(g_, at.body_pitch_rad, 0.0, 0.0);
          pose.pivot_m = pivots.pivot_m;
          r.climb = height > 0.0 ? ClimbAt(pose, pod, height) : model::ClimbCheck{};
          if (height <= 0.0) {
            r.climb.margin = kMaxClimbMargin;
            r.climb.climbable = true;
          }
        }
      }
    }
    i = end;
  }
}

void Predictor::PathOfCommand(double vx_mps, double wz_radps, const Pose2& pose, double round_trip_s) {
  const auto at = [&](double t) {
    Pose2 q = pose;
    q.yaw_rad = pose.yaw_rad + wz_radps * t;
    if (std::abs(wz_radps) < 1e-9) {
      q.x_m += vx_mps * t * std::cos(pose.yaw_rad);
      q.y_m += vx_mps * t * std::sin(pose.yaw_rad);
    } else {
      const double r = vx_mps / wz_radps;
      q.x_m += r * (std::sin(q.yaw_rad) - std::sin(pose.yaw_rad));
      q.y_m -= r * (std::cos(q.yaw_rad) - std::cos(pose.yaw_rad));
    }
    q.yaw_rad = WrapRad(q.yaw_rad);
    return q;
  };
  for (std::size_t i = 0; i < kPathPoses; ++i) {
    out_.path[i] = at(options_.path_horizon_s * static_cast<double>(i) / static_cast<double>(kPathPoses - 1));
  }
  out_.round_trip_s = std::max(0.0, round_trip_s);
  out_.after_round_trip = at(out_.round_trip_s);
}

const Prediction& Predictor::Predict(const TerrainMemory& memory, double vx_mps, double wz_radps,
                                     const Pose2& pose, double round_trip_s) {
  out_.valid = false;
  out_.n_samples = 0;
  out_.n_risers = 0;
  PathOfCommand(vx_mps, wz_radps, pose, round_trip_s);
  if (!memory.seeded()) {
    out_.reason = "no terrain memory yet";
    return out_;
  }
  if (!std::isfinite(vx_mps) || !std::isfinite(wz_radps)) {
    out_.reason = "the command is not finite";
    return out_;
  }
  BuildPath(memory);
  const EstimateSample& e = memory.latest();
  body_pitch_rad_ = e.body_pitch_rad;
  const SagittalPose now = PoseFromPitches(g_, e.body_pitch_rad, e.body_pitch_rad + e.config.front.alpha_rad,
                                           e.body_pitch_rad + e.config.rear.alpha_rad);
  const Path path{*this};
  for (std::size_t j = 0; j < 3; ++j) arc_now_[j] = path.Project(memory.origin_m() + now.axle_m[j]);
  out_.known_ahead_m = std::max(0.0, arc_[n_ - 1] - arc_now_[0]);
  const double speed = std::abs(vx_mps);
  const double dir = vx_mps < 0.0 ? -1.0 : 1.0;
  const auto steps = static_cast<std::size_t>(std::floor(options_.horizon_m / options_.step_m + 1e-9)) + 1;
  out_.min_stability = kInf;
  std::array<double, 3> arcs{};
  for (std::size_t k = 0; k < std::min(steps, kMaxSamples); ++k) {
    PredictedSample& s = out_.samples[k];
    s = PredictedSample{};
    const double d = dir * options_.step_m * static_cast<double>(k);
    s.time_s = speed >= options_.min_speed_mps ? std::abs(d) / speed : (k == 0 ? 0.0 : kInf);
    s.placed = Place(d, &s, &arcs);
    if (s.placed) Score(vx_mps, wz_radps, &s);
    // The least stability where the body's place is known (the front pod's ground ahead
    // continues the traced one's direction and roll).
    if (s.placed && s.known[0] && s.stability < out_.min_stability) {
      out_.min_stability = s.stability;
      out_.min_stability_distance_m = d;
    }
    ++out_.n_samples;
  }
  if (out_.min_stability == kInf) out_.min_stability = 0.0;
  if (vx_mps >= 0.0) FindRisers(speed);
  out_.valid = true;
  out_.reason = "";
  return out_;
}

}  // namespace rover::assist
