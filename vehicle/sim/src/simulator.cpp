// Quasi-static kinematic plant: see the header for the method and its simplifications.
#include "rover/sim/simulator.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

#include "rover/common/status.hpp"
#include "rover/model/model.hpp"
#include "rover/model/spatial.hpp"

namespace rover::sim {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;
// Constraint rows are weighted this much more than the wheel-travel rows, so the solve
// stays on the constraint manifold to ~(slip / kConstraintWeight^2), far below 1 nm.
constexpr double kConstraintWeight = 1.0e4;
// Weight of "hold the body pitch" [m/rad]. While only the end pods carry the body it
// picks the otherwise free direction; with all pods down it is a viscous resistance of
// the body to pitching, standing in for the loads that a kinematic plant does not have
// (without it the least-squares travel fit pitches the body freely, since body pitch
// about the central axle is the mechanism's "squat" freedom).
constexpr double kPitchHoldWeight = 0.3;
// The central wheel counts as lifted when the end pods alone leave it this far above
// its path [m]; orders of magnitude above the solve's own error.
constexpr double kLiftTolerance = 1.0e-7;
constexpr double kMaxSubstepS = 0.005;
// Gravity stand-in while the central pod is lifted: the body "wants" to sink at this
// speed [m/s], weighted against the end pods' wheel travel with kSinkWeight. The end
// pods' traction wins while they actively lift the body (climbing), but a body left
// hanging on spread-in pods settles back onto its central wheels by slipping them apart.
constexpr double kSinkSpeedMps = 0.1;
constexpr double kSinkWeight = 0.3;

// A path cell rising this much per unit of x starts a face (84 deg; a wheel meeting a
// face at least R high makes the path vertical there).
constexpr double kFaceRisePerRun = 10.0;
// A pod within this of a face's foot [m] stands at it (the solve holds it there to far
// less); past it, it has started up the face.
constexpr double kFootToleranceM = 1.0e-4;
// A pod stalled at a face tries again once it has backed this far away from it [m].
constexpr double kBackOffM = 0.01;

// Sagittal rotation by a pitch theta (right-handed about y, + nose down) of (x, z).
Eigen::Vector2d Rot(double th, const Eigen::Vector2d& v) {
  const double c = std::cos(th);
  const double s = std::sin(th);
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y()};
}
// d Rot(th) v / d th.
Eigen::Vector2d DRot(double th, const Eigen::Vector2d& v) {
  const double c = std::cos(th);
  const double s = std::sin(th);
  return {-s * v.x() + c * v.y(), -c * v.x() - s * v.y()};
}
Eigen::Vector2d Sagittal(const Eigen::Vector3d& v) { return {v.x(), v.z()}; }

// The model's rotations (rover/model/spatial.hpp), under the short names used here; the
// model has no yaw rotation (its frames are body-fixed), so that one stays local.
constexpr auto* Rx = &model::RotX;
constexpr auto* Ry = &model::RotY;
Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// Indices into the sagittal unknown vector u.
enum : int { kX = 0, kZ, kTh, kA1, kA2, kS1, kS2, kS0 };

int PodAlphaIndex(int j) { return j == 1 ? kA1 : kA2; }
int PodSIndex(int j) { return j == 0 ? kS0 : (j == 1 ? kS1 : kS2); }

// Wheel indices of pod j in the project's wheel order (right, left).
std::array<int, 2> PodWheels(int j) {
  if (j == 1) return {0, 1};
  if (j == 0) return {2, 3};
  return {4, 5};
}

}  // namespace

Simulator::Simulator(SimOptions options) : options_(std::move(options)), rng_(options_.seed) {
  const model::Geometry& g = options_.geometry;
  // The config loaders check these for user input; here they are preconditions.
  ROVER_CHECK(g.wheel_radius_m > 0.0 && g.half_track_m > 0.0 && options_.path_resolution_m > 0.0 &&
                  options_.path_resolution_m <= 0.05,
              "Simulator: requires wheel_radius_m > 0, half_track_m > 0, 0 < path_resolution_m <= 0.05");
  p_OC0_ = Sagittal(g.p_OC0_B);
  for (int j = 1; j <= 2; ++j) {
    p_OJ_[j] = Sagittal(g.end_pod(j).p_OJ_B);
    p_JC_[j] = Sagittal(g.end_pod(j).p_JC_P);
  }
  if (std::isnan(options_.start_x_m)) options_.start_x_m = options_.course.start_x_m;

  // Wheel-centre paths: each track's profile dilated by a disc of radius R.
  dx_ = options_.path_resolution_m;
  const double R = g.wheel_radius_m;
  const double reach = 2.0 * (std::abs(p_JC_[1].x()) + std::abs(p_JC_[2].x()) + R) + 2.0;
  grid_x0_ = std::min(0.0, options_.start_x_m) - reach;
  const double x_end = std::max(options_.course.LengthM(), options_.start_x_m) + reach;
  const auto n = static_cast<std::size_t>(std::ceil((x_end - grid_x0_) / dx_)) + 1;
  const auto w = static_cast<std::size_t>(std::floor(R / dx_));
  std::vector<double> cap(w + 1);
  for (std::size_t k = 0; k <= w; ++k) {
    const double off = static_cast<double>(k) * dx_;
    cap[k] = std::sqrt(std::max(0.0, R * R - off * off));
  }
  auto dilate = [&](const std::vector<ProfilePoint>& track, std::vector<double>& zc) {
    std::vector<double> h(n);
    for (std::size_t i = 0; i < n; ++i) {
      h[i] = TerrainCourse::HeightAt(track, grid_x0_ + static_cast<double>(i) * dx_);
    }
    zc.assign(n, -1e9);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t lo = i >= w ? i - w : 0;
      const std::size_t hi = std::min(n - 1, i + w);
      double best = -1e9;
      for (std::size_t k = lo; k <= hi; ++k) {
        const std::size_t off = k > i ? k - i : i - k;
        best = std::max(best, h[k] + cap[off]);
      }
      zc[i] = best;
    }
  };
  dilate(options_.course.left, zc_left_);
  dilate(options_.course.right, zc_right_);
  zc_mid_.resize(n);
  path_s_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    zc_mid_[i] = 0.5 * (zc_left_[i] + zc_right_[i]);
    path_s_[i] = i == 0 ? 0.0 : path_s_[i - 1] + std::hypot(dx_, zc_mid_[i] - zc_mid_[i - 1]);
  }
  FindFaces();

  // Initial configuration: level body, pods at the start, then a static solve.
  Vec8 u = Vec8::Zero();
  u(kX) = options_.start_x_m;
  const double x_c0 = u(kX) + p_OC0_.x();
  u(kZ) = PathHeightAt(x_c0) - p_OC0_.y();
  for (int j = 1; j <= 2; ++j) u(PodSIndex(j)) = PathSAtX(u(kX) + p_OJ_[j].x() + p_JC_[j].x());
  u(kS0) = PathSAtX(x_c0);
  Solve(u, {u(kS0), u(kS1), u(kS2)}, true, 0.0, 0.0, 0.0, kPitchHoldWeight);
  const Result r = Advance(u, {0.0, 0.0, 0.0}, 0.0, false);
  u_ = r.u;
  central_contact_ = r.central_contact;

  std::mt19937 unit_rng(options_.imu_unit_seed);
  for (std::size_t k = 0; k < 3; ++k) {
    imus_[k] = ImuModel(options_.imu, options_.imu_mounting[k], options_.imu_time_offset_s[k],
                        options_.sensor_noise, unit_rng, rng_);
  }
  const WheelRates zero = WheelRates::Zero();
  UpdateTruth(u_, central_contact_, 0.0, zero, {0.0, 0.0, 0.0});
  for (std::size_t k = 0; k < 3; ++k) R_prev_[k] = truth_.R_WP[k];
  p_imu_prev_ = ImuPoints();
  for (auto& v : v_imu_prev_) v.setZero();
  Sample(0.0, zero);
}

double Simulator::TrackHeightAt(const std::vector<double>& zc, double x_m) const {
  const double f = (x_m - grid_x0_) / dx_;
  if (!(f > 0.0)) return zc.front();
  const auto last = static_cast<double>(zc.size() - 1);
  if (f >= last) return zc.back();
  const auto i = static_cast<std::size_t>(f);
  const double t = f - static_cast<double>(i);
  return zc[i] + t * (zc[i + 1] - zc[i]);
}

double Simulator::PathHeightAt(double x_m) const { return TrackHeightAt(zc_mid_, x_m); }

double Simulator::PathSAtX(double x_m) const {
  const double f = (x_m - grid_x0_) / dx_;
  if (!(f > 0.0)) return f * dx_;  // flat extrapolation before the grid
  const auto last = static_cast<double>(path_s_.size() - 1);
  if (f >= last) return path_s_.back() + (f - last) * dx_;
  const auto i = static_cast<std::size_t>(f);
  const double t = f - static_cast<double>(i);
  return path_s_[i] + t * (path_s_[i + 1] - path_s_[i]);
}

void Simulator::FindFaces() {
  faces_.clear();
  if (!options_.climb_limit) return;
  const double R = options_.geometry.wheel_radius_m;
  for (std::size_t i = 0; i + 1 < zc_mid_.size(); ++i) {
    if (!(zc_mid_[i + 1] - zc_mid_[i] > kFaceRisePerRun * dx_)) continue;
    // The face, then the arc over its edge while the path still rises.
    std::size_t top = i + 1;
    while (top + 1 < zc_mid_.size() && zc_mid_[top + 1] > zc_mid_[top]) ++top;
    const double height = zc_mid_[top] - zc_mid_[i];
    if (height >= R) faces_.push_back(Face{path_s_[i], height});
    i = top;
  }
}

void Simulator::UpdateClimbLimits(const Vec8& u, double ds_max_m) {
  const model::Geometry& g = options_.geometry;
  for (int j = model::kFrontPod; j <= model::kRearPod; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    const double s = u(PodSIndex(j));
    // A stalled pod stays stalled until it backs away: wheels spinning against a face
    // do not lift it, whatever the others' slipping does to the pose meanwhile.
    if (truth_.climb_blocked[jj] && s > s_max_[jj] - kBackOffM) continue;
    s_max_[jj] = std::numeric_limits<double>::infinity();
    truth_.climb_blocked[jj] = false;
    for (const Face& f : faces_) {
      if (f.s_foot_m < s - kFootToleranceM) continue;  // behind it, or on its way up
      if (f.s_foot_m > s + ds_max_m + kFootToleranceM) break;
      // At its foot: the pod's load turns about its pivot. (The central pod, rigid with
      // the body, has none of its own: the end pods' pivots carry it up.)
      const Eigen::Vector2d pivot = Eigen::Vector2d(u(kX), u(kZ)) + Rot(u(kTh), p_OJ_[j]);
      const Eigen::Vector2d axle = AxleC(u, j) - pivot;
      if (!model::PodClimb(g, axle.x(), axle.y(), f.height_m, model::PodClimbLoads(g, j)).climbable) {
        s_max_[jj] = f.s_foot_m;
        truth_.climb_blocked[jj] = true;
      }
      break;
    }
  }
}

Simulator::PathPoint Simulator::PathAt(double s) const {
  PathPoint out;
  if (!(s > 0.0)) {
    out.p = {grid_x0_ + s, zc_mid_.front()};
    out.tangent = {1.0, 0.0};
    return out;
  }
  if (s >= path_s_.back()) {
    out.p = {grid_x0_ + static_cast<double>(path_s_.size() - 1) * dx_ + (s - path_s_.back()), zc_mid_.back()};
    out.tangent = {1.0, 0.0};
    return out;
  }
  const auto it = std::upper_bound(path_s_.begin(), path_s_.end(), s);
  const auto i1 = static_cast<std::size_t>(it - path_s_.begin());
  const std::size_t i0 = i1 - 1;
  const Eigen::Vector2d a{grid_x0_ + static_cast<double>(i0) * dx_, zc_mid_[i0]};
  const Eigen::Vector2d b{a.x() + dx_, zc_mid_[i1]};
  const double len = path_s_[i1] - path_s_[i0];
  out.tangent = (b - a) / len;
  out.p = a + out.tangent * (s - path_s_[i0]);
  return out;
}

Eigen::Vector2d Simulator::AxleC(const Vec8& u, int j) const {
  const Eigen::Vector2d O{u(kX), u(kZ)};
  if (j == 0) return O + Rot(u(kTh), p_OC0_);
  return O + Rot(u(kTh), p_OJ_[j]) + Rot(u(kTh) + u(PodAlphaIndex(j)), p_JC_[j]);
}

void Simulator::Solve(Vec8& u, const std::array<double, 3>& s_target, bool central_contact, double theta_ref,
                      double z_ref, double sink_weight, double pitch_weight) const {
  const double s0_fixed = u(kS0);
  const double R = options_.geometry.wheel_radius_m;
  // A pod stalled at a face stalls the mechanism: the body's pitch, the free direction,
  // is held as stiffly as the constraints, so what the others' wheels roll is all slip.
  if (std::any_of(s_max_.begin(), s_max_.end(), [](double s) { return std::isfinite(s); })) {
    pitch_weight = kConstraintWeight;
  }
  Eigen::Matrix<double, 13, 1> r;
  Eigen::Matrix<double, 13, 8> J;
  for (int it = 0; it < 8; ++it) {
    r.setZero();
    J.setZero();
    const double th = u(kTh);
    for (int j = 1; j <= 2; ++j) {
      const int row = j == 1 ? 0 : 2;
      const int ia = PodAlphaIndex(j);
      const int is = PodSIndex(j);
      const PathPoint P = PathAt(u(is));
      r.segment<2>(row) = kConstraintWeight * (AxleC(u, j) - P.p);
      J.block<2, 2>(row, kX) = kConstraintWeight * Eigen::Matrix2d::Identity();
      const Eigen::Vector2d d_alpha = DRot(th + u(ia), p_JC_[j]);
      J.block<2, 1>(row, kTh) = kConstraintWeight * (DRot(th, p_OJ_[j]) + d_alpha);
      J.block<2, 1>(row, ia) = kConstraintWeight * d_alpha;
      J.block<2, 1>(row, is) = -kConstraintWeight * P.tangent;
    }
    if (central_contact) {
      const PathPoint P = PathAt(u(kS0));
      r.segment<2>(4) = kConstraintWeight * (AxleC(u, 0) - P.p);
      J.block<2, 2>(4, kX) = kConstraintWeight * Eigen::Matrix2d::Identity();
      J.block<2, 1>(4, kTh) = kConstraintWeight * DRot(th, p_OC0_);
      J.block<2, 1>(4, kS0) = -kConstraintWeight * P.tangent;
      r(8) = Rolled(u, 0) - s_target[0];
      J(8, kS0) = 1.0;
      J(8, kTh) = -R;
    } else {
      r(4) = kConstraintWeight * (u(kS0) - s0_fixed);
      J(4, kS0) = kConstraintWeight;
      r(8) = sink_weight * (u(kZ) - z_ref);
      J(8, kZ) = sink_weight;
    }
    r(9) = pitch_weight * (th - theta_ref);
    J(9, kTh) = pitch_weight;
    // A pod at the foot of a face it cannot climb goes no further (one-sided).
    for (int j = 0; j < 3; ++j) {
      const int is = PodSIndex(j);
      const double over = u(is) - s_max_[static_cast<std::size_t>(j)];
      if (over > 0.0) {
        r(10 + j) = kConstraintWeight * over;
        J(10 + j, is) = kConstraintWeight;
      }
    }
    r(6) = Rolled(u, 1) - s_target[1];
    J(6, kS1) = 1.0;
    J(6, kTh) = J(6, kA1) = -R;
    r(7) = Rolled(u, 2) - s_target[2];
    J(7, kS2) = 1.0;
    J(7, kTh) = J(7, kA2) = -R;
    Eigen::Matrix<double, 8, 8> H = J.transpose() * J;
    H.diagonal().array() += 1e-12;
    Vec8 delta = -H.ldlt().solve(J.transpose() * r);
    if (!delta.allFinite()) return;
    // Trust region: a step never turns an angle by more than 0.1 rad, so the solve
    // cannot jump to the mechanism's other assembly branch.
    const double max_turn = delta.segment<3>(kTh).lpNorm<Eigen::Infinity>();
    if (max_turn > 0.1) delta *= 0.1 / max_turn;
    u += delta;
    if (delta.lpNorm<Eigen::Infinity>() < 1e-13) break;
  }
}

double Simulator::Rolled(const Vec8& u, int j) const {
  const double pitch = j == 0 ? u(kTh) : u(kTh) + u(PodAlphaIndex(j));
  return u(PodSIndex(j)) - options_.geometry.wheel_radius_m * pitch;
}

double Simulator::TravelError(const Vec8& u, const std::array<double, 3>& target,
                              bool central_contact) const {
  double e = std::max(std::abs(Rolled(u, 1) - target[1]), std::abs(Rolled(u, 2) - target[2]));
  if (central_contact) e = std::max(e, std::abs(Rolled(u, 0) - target[0]));
  return e;
}

Simulator::Result Simulator::Advance(const Vec8& u0, const std::array<double, 3>& ds, double h,
                                     bool oracle) const {
  // Regularisers (pitch damping, gravity sink) only act when the wheel rates leave a
  // choice: wheel rates that the mechanism can follow exactly (e.g. the oracle's) are
  // followed exactly, so a commanded no-slip motion really shows zero slip.
  constexpr double kExact = 1e-9;  // [m] travel error that counts as "followed"
  const std::array<double, 3> target{Rolled(u0, 0) + ds[0], Rolled(u0, 1) + ds[1], Rolled(u0, 2) + ds[2]};
  const double z_sink = u0(kZ) - kSinkSpeedMps * h;
  Result out;
  out.u = u0;
  if (oracle) {
    Solve(out.u, target, false, u0(kTh), z_sink, kConstraintWeight, kPitchHoldWeight);
  } else {
    // Pitch hold: the one free direction while the end pods alone carry the body.
    Solve(out.u, target, false, u0(kTh), z_sink, 0.0, kPitchHoldWeight);
    const bool sinking = out.u(kZ) <= z_sink + kExact;
    if (!(TravelError(out.u, target, false) < kExact && sinking)) {
      out.u = u0;
      Solve(out.u, target, false, u0(kTh), z_sink, kSinkWeight, kPitchHoldWeight);
    }
  }
  const Eigen::Vector2d c0 = AxleC(out.u, 0);
  if (c0.y() - PathHeightAt(c0.x()) > kLiftTolerance) {
    out.u(kS0) = PathSAtX(c0.x());
    out.central_contact = false;
    return out;
  }
  out.u = u0;
  if (!oracle) {
    Solve(out.u, target, true, u0(kTh), 0.0, 0.0, 0.0);
    if (TravelError(out.u, target, true) < kExact) {
      out.central_contact = true;
      return out;
    }
    out.u = u0;
  }
  Solve(out.u, target, true, u0(kTh), 0.0, 0.0, kPitchHoldWeight);
  out.central_contact = true;
  return out;
}

void Simulator::UpdateTruth(const Vec8& u, bool central_contact, double dt_s, const WheelRates& cmd,
                            const std::array<double, 3>& ds_cmd) {
  const model::Geometry& g = options_.geometry;
  const double d = g.half_track_m;
  auto roll_at = [&](double x) {
    const double dz = TrackHeightAt(zc_left_, x) - TrackHeightAt(zc_right_, x);
    return std::asin(std::clamp(dz / (2.0 * d), -1.0, 1.0));
  };
  const Eigen::Vector3d p_WO_old = truth_.X_WB.translation();
  const double th = u(kTh);
  const double roll_b = roll_at(AxleC(u, 0).x());
  const Eigen::Matrix3d R_WB = Rz(yaw_) * Ry(th) * Rx(roll_b);
  const Eigen::Vector3d p_WO{p_W_xy_.x(), p_W_xy_.y(), u(kZ)};

  GroundTruth& t = truth_;
  t.X_WB.linear() = R_WB;
  t.X_WB.translation() = p_WO;
  t.yaw_rad = yaw_;
  t.pitch_rad = th;
  t.roll_rad = roll_b;
  t.course_x_m = u(kX);
  t.R_WP[0] = R_WB;
  t.p_WC[0] = p_WO + R_WB * g.p_OC0_B;
  t.in_contact = {central_contact, true, true};
  auto elevation_x = [](const Eigen::Matrix3d& R) { return std::asin(std::clamp(R(2, 0), -1.0, 1.0)); };
  auto path_elev = [&](double s) {
    const Eigen::Vector2d tan = PathAt(s).tangent;
    return std::atan2(tan.y(), tan.x());
  };
  for (int j = 1; j <= 2; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    const double alpha = u(PodAlphaIndex(j));
    const double beta = roll_at(AxleC(u, j).x()) - roll_b;
    const Eigen::Matrix3d R_WP = R_WB * Ry(alpha) * Rx(beta);
    t.R_WP[jj] = R_WP;
    t.p_WC[jj] = p_WO + R_WB * g.end_pod(j).p_OJ_B + R_WP * g.end_pod(j).p_JC_P;
    model::EndPodAngles& a = t.config.end_pod(j);
    a.alpha_rad = alpha;
    a.beta_rad = beta;
    a.gamma_rad = elevation_x(R_WP) - path_elev(u(PodSIndex(j)));
  }
  t.config.gamma0_rad = elevation_x(R_WB) - path_elev(u(kS0));
  const Eigen::Vector2d c0 = AxleC(u, 0);
  t.central_clearance_m = central_contact ? 0.0 : c0.y() - PathHeightAt(c0.x());

  const double R = g.wheel_radius_m;
  for (int j = 0; j < 3; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    const std::array<int, 2> w = PodWheels(j);
    PodSlip& slip = t.slip[jj];
    if (dt_s > 0.0 && t.in_contact[jj]) {
      slip.longitudinal_mps = (Rolled(u, j) - rolled_prev_[jj] - ds_cmd[jj]) / dt_s;
      const double wz = R * (cmd(w[0]) - cmd(w[1])) / (2.0 * d);
      slip.yaw_radps = wz - yaw_rate_;
    } else {
      slip = PodSlip{};
    }
  }
  for (int j = 0; j < 3; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    const std::array<int, 2> w = PodWheels(j);
    if (dt_s > 0.0 && t.in_contact[jj]) {
      const double mean = (Rolled(u, j) - rolled_prev_[jj]) / (R * dt_s);
      const double half_diff = yaw_rate_ * d / R;
      t.no_slip_wheel_rates_radps(w[0]) = mean + half_diff;
      t.no_slip_wheel_rates_radps(w[1]) = mean - half_diff;
    } else {
      t.no_slip_wheel_rates_radps(w[0]) = cmd(w[0]);
      t.no_slip_wheel_rates_radps(w[1]) = cmd(w[1]);
    }
  }
  for (int j = 0; j < 3; ++j) {
    t.path_s_m[static_cast<std::size_t>(j)] = u(PodSIndex(j));
    rolled_prev_[static_cast<std::size_t>(j)] = Rolled(u, j);
  }
  t.v_WO_B =
      dt_s > 0.0 ? Eigen::Vector3d(R_WB.transpose() * (p_WO - p_WO_old) / dt_s) : Eigen::Vector3d::Zero();
}

StepStatus Simulator::Step(const WheelRates& cmd_in, double dt_s) {
  if (!(dt_s > 0.0) || !(dt_s <= 1.0)) return StepStatus::kInvalidInput;
  const model::Geometry& g = options_.geometry;
  const double lim = g.wheel_rate_limit_radps;
  WheelRates cmd;
  for (int i = 0; i < 6; ++i) {
    const double v = cmd_in(i);
    cmd(i) = std::isfinite(v) ? std::clamp(v, -lim, lim) : 0.0;
  }
  const double R = g.wheel_radius_m;
  const double d = g.half_track_m;
  std::array<double, 3> v_path{};
  std::array<double, 3> wz{};
  for (int j = 0; j < 3; ++j) {
    const std::array<int, 2> w = PodWheels(j);
    v_path[static_cast<std::size_t>(j)] = 0.5 * R * (cmd(w[0]) + cmd(w[1]));
    wz[static_cast<std::size_t>(j)] = R * (cmd(w[0]) - cmd(w[1])) / (2.0 * d);
  }
  const int n = std::clamp(static_cast<int>(std::ceil(dt_s / kMaxSubstepS - 1e-9)), 1, 200);
  const double h = dt_s / n;
  const double yaw_start = yaw_;
  const double ds_max_m = std::max({std::abs(v_path[0]), std::abs(v_path[1]), std::abs(v_path[2])}) * h;
  for (int k = 0; k < n; ++k) {
    if (!faces_.empty()) UpdateClimbLimits(u_, ds_max_m);
    const Result r = Advance(u_, {v_path[0] * h, v_path[1] * h, v_path[2] * h}, h, false);
    // Yaw rate: mean of the in-contact pods' differential yaw rates.
    const double yaw_rate = r.central_contact ? (wz[0] + wz[1] + wz[2]) / 3.0 : 0.5 * (wz[1] + wz[2]);
    const double yaw_mid = yaw_ + 0.5 * yaw_rate * h;
    const double dx = r.u(kX) - u_(kX);
    p_W_xy_ += dx * Eigen::Vector2d(std::cos(yaw_mid), std::sin(yaw_mid));
    yaw_ += yaw_rate * h;
    u_ = r.u;
    central_contact_ = r.central_contact;
  }
  for (std::size_t i = 0; i < 6; ++i) wheel_angle_rad_[i] += cmd(static_cast<Eigen::Index>(i)) * dt_s;
  yaw_rate_ = (yaw_ - yaw_start) / dt_s;
  truth_.time_s += dt_s;
  UpdateTruth(u_, central_contact_, dt_s, cmd, {v_path[0] * dt_s, v_path[1] * dt_s, v_path[2] * dt_s});
  Sample(dt_s, cmd);
  return StepStatus::kOk;
}

bool Simulator::Dropped(SensorId id) const {
  const double t = truth_.time_s;
  for (const Dropout& d : options_.dropouts) {
    if (d.sensor == id && t >= d.t0_s && t < d.t1_s) return true;
  }
  return false;
}

std::array<Eigen::Vector3d, 3> Simulator::ImuPoints() const {
  const hw::ImuMountings& m = options_.imu_mounting;
  return {truth_.X_WB.translation() + truth_.R_WP[0] * m[0].p_FI_F_m,
          truth_.p_WC[1] + truth_.R_WP[1] * m[1].p_FI_F_m, truth_.p_WC[2] + truth_.R_WP[2] * m[2].p_FI_F_m};
}

void Simulator::Sample(double dt_s, const WheelRates& cmd) {
  std::normal_distribution<double> n01(0.0, 1.0);
  frame_.stamp_s = truth_.time_s;
  frame_.dt_s = dt_s;
  const Eigen::Vector3d g_W{0.0, 0.0, options_.geometry.gravity_mps2};
  const SensorId ids[3] = {SensorId::kBodyImu, SensorId::kFrontImu, SensorId::kRearImu};
  hw::ImuSample* imus[3] = {&frame_.body_imu, &frame_.front_imu, &frame_.rear_imu};
  const std::array<Eigen::Vector3d, 3> p_imu = ImuPoints();
  for (std::size_t k = 0; k < 3; ++k) {
    // Motion acceleration of the IMU's point: the change of its mean velocity over the
    // last two frames (what an integrating accelerometer's velocity increments give).
    Eigen::Vector3d a_W = Eigen::Vector3d::Zero();
    if (dt_s > 0.0) {
      const Eigen::Vector3d v = (p_imu[k] - p_imu_prev_[k]) / dt_s;
      a_W = (v - v_imu_prev_[k]) / dt_s;
      v_imu_prev_[k] = v;
      p_imu_prev_[k] = p_imu[k];
    }
    if (!options_.imu.motion_acceleration) a_W.setZero();
    truth_.a_W[k] = a_W;
    const Eigen::Matrix3d& R_now = truth_.R_WP[k];
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    if (dt_s > 0.0) {
      const Eigen::AngleAxisd aa(R_prev_[k].transpose() * R_now);
      w = aa.angle() * aa.axis() / dt_s;
    }
    R_prev_[k] = R_now;
    if (k == 0) truth_.w_WB_B = w;
    // The IMU's pod (the body IMU sits on the central pod's frame) drives its vibration.
    const std::array<int, 2> pw = PodWheels(static_cast<int>(k));
    const auto r = static_cast<std::size_t>(pw[0]);
    const auto l = static_cast<std::size_t>(pw[1]);
    const ImuTruth in{w, R_now.transpose() * (a_W + g_W), 0.5 * (wheel_angle_rad_[r] + wheel_angle_rad_[l]),
                      0.5 * (cmd(pw[0]) + cmd(pw[1]))};
    Eigen::Vector3d gyro;
    Eigen::Vector3d accel;
    imus_[k].Measure(in, dt_s, rng_, n01, &gyro, &accel);
    hw::ImuSample& s = *imus[k];
    s.valid = !Dropped(ids[k]);
    if (s.valid) {
      s.gyro_radps = gyro;
      s.accel_mps2 = accel;
      // Each sample is its step's mean (the increments over the step, divided by it),
      // so the running sums are exact increments between any two frames.
      s.gyro_integral_rad += dt_s * s.gyro_radps;
      s.accel_integral_mps += dt_s * s.accel_mps2;
    } else {
      s.gyro_radps.setZero();
      s.accel_mps2.setZero();
    }
    s.integrals_valid = s.valid;
    // The model interpolates its inputs back by at most one step (none before the first).
    s.sample_age_s = std::clamp(options_.imu_time_offset_s[k], 0.0, dt_s);
  }
  SampleEncoders(dt_s, cmd, n01);
}

void Simulator::SampleEncoders(double dt_s, const WheelRates& cmd, std::normal_distribution<double>& n01) {
  const bool noisy = options_.sensor_noise;
  const bool counted_rate = noisy && options_.wheel_rate_from_counts;
  const double quantum = kTwoPi / options_.wheel_encoder_counts_per_rev;
  frame_.wheels.valid = !Dropped(SensorId::kWheelEncoders);
  for (std::size_t i = 0; i < 6; ++i) {
    const double nr = n01(rng_);
    const double counted = std::round(wheel_angle_rad_[i] / quantum) * quantum;
    frame_.wheels.angle_rad[i] = counted;
    if (counted_rate) {
      frame_.wheels.rate_radps[i] = dt_s > 0.0 ? (counted - counted_angle_prev_rad_[i]) / dt_s : 0.0;
    } else {
      frame_.wheels.rate_radps[i] =
          cmd(static_cast<Eigen::Index>(i)) + (noisy ? options_.wheel_rate_noise_radps * nr : 0.0);
    }
    counted_angle_prev_rad_[i] = counted;
  }
  const SensorId jid[2] = {SensorId::kFrontJoints, SensorId::kRearJoints};
  for (int j = 1; j <= 2; ++j) {
    hw::JointEncoderSample& je = frame_.pod_joints(j);
    const double na = n01(rng_);
    const double nb = n01(rng_);
    const double sj = noisy ? options_.joint_encoder_noise_rad : 0.0;
    je.valid = options_.joint_encoders_enabled && !Dropped(jid[j - 1]);
    const model::EndPodAngles& a = truth_.config.end_pod(j);
    je.alpha_rad = je.valid ? a.alpha_rad + sj * na : 0.0;
    je.beta_rad = je.valid ? a.beta_rad + sj * nb : 0.0;
  }
}

void UseCalibratedSensors(SimOptions* options) {
  options->imu = ImuNoise::Calibrated();
  options->imu_time_offset_s = {0.0, 0.0, 0.0};
  options->wheel_rate_from_counts = false;
}

WheelRates Simulator::NoSlipWheelRates(double speed_mps, double yaw_rate_radps, double dt_s) const {
  const model::Geometry& g = options_.geometry;
  const double h = dt_s > 0.0 ? dt_s : kMaxSubstepS;
  const double ds = speed_mps * h;
  const Result r = Advance(u_, {ds, ds, ds}, h, true);
  WheelRates out;
  for (int j = 0; j < 3; ++j) {
    // A lifted central pod spins at the commanded speed: nothing tells a controller
    // that it is in the air.
    const double v = (j == 0 && !r.central_contact) ? speed_mps : (Rolled(r.u, j) - Rolled(u_, j)) / h;
    const std::array<int, 2> w = PodWheels(j);
    const double diff = yaw_rate_radps * g.half_track_m;
    out(w[0]) = (v + diff) / g.wheel_radius_m;
    out(w[1]) = (v - diff) / g.wheel_radius_m;
  }
  return out;
}

Eigen::Vector3d VelocityOfOInLevelHeading(const GroundTruth& truth) {
  const Eigen::Matrix3d R_HW = Eigen::AngleAxisd(-truth.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return R_HW * truth.X_WB.linear() * truth.v_WO_B;
}

}  // namespace rover::sim
