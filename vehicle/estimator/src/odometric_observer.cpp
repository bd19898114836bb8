// The odometric contact observer (docs/ESTIMATOR.md "The odometric observer"): the
// direction of each axle's velocity from the wheel speeds alone, a least-squares solve
// with priors on the common rotation and an optional weak level anchor.
#include <Eigen/Cholesky>

#include <algorithm>
#include <array>
#include <cmath>
#include "estimator_internal.hpp"

namespace rover::estimator {
namespace {
using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;

// The odometric contact observer's least-squares problem (Estimator::UpdateGamma), per
// pod [central, front, rear] in the level heading frame H.
struct ContactProblem {
  std::array<Eigen::Vector2d, 3> a;  ///< velocity of the axle midpoint relative to O [m/s]
  std::array<double, 3> elev{};      ///< elevation of the pod's x axis [rad]
  std::array<double, 3> s{};         ///< rolling speed of the pod's wheels [m/s]
  std::array<double, 3> w_along{1.0, 1.0, 1.0};
  Eigen::Vector2d a_mean = Eigen::Vector2d::Zero();
  Eigen::Vector2d v_prev = Eigen::Vector2d::Zero();  ///< the last solution's v_O [m/s]
  std::array<double, 3> eps_prev{};                  ///< the last solution's path directions [rad]
  double v_min = 0.0;                                ///< gamma_min_speed_mps
  double along_weight = 1.0;                         ///< gamma_along_weight
  double spread_sigma = 0.0;                         ///< gamma_common_sigma_mps
  double lambda_abs = 0.0;                           ///< weight of the absolute level anchor
};

constexpr double kPriorV = 0.01;    // [1]
constexpr double kPriorEps = 0.02;  // [m/s per rad]

// The common rotation of all axle velocities (v_O + a_bar and every eps_j) is only
// observable through the spread of the a_j; with little spread it would be driven
// by gyro bias and noise. A prior of noise-level information along that direction
// makes its gain spread^2 / (spread^2 + sigma^2).
void AddCommonRotationPrior(const ContactProblem& p, const Vec5& x, Mat5* A, Vec5* b) {
  Vec5 c;
  const Eigen::Vector2d w = x.head<2>() + p.a_mean;
  c << -w.y(), w.x(), 1.0, 1.0, 1.0;
  const double c_norm = c.norm();
  c /= c_norm;
  Vec5 dprev;
  dprev << x.head<2>() - p.v_prev, Wrap(x(2) - p.eps_prev[0]), Wrap(x(3) - p.eps_prev[1]),
      Wrap(x(4) - p.eps_prev[2]);
  const double lambda = p.spread_sigma * p.spread_sigma;
  *A += lambda * c * c.transpose();
  *b -= lambda * c * c.dot(dprev);
  // Absolute anchor: the common angle phi = mean over the END pods of
  // (eps_j - elev_j) = -their mean gamma, pulled toward 0 along c only. The end
  // pods hang on their pitch joints and on uniform ground lie near parallel to it
  // whatever the body's pitch; the central pod is rigid with the body, whose pitch
  // over the ground is free (a level body on a ramp, or after a step), so it does not
  // count.
  if (p.lambda_abs > 0.0) {
    const double phi = 0.5 * (Wrap(x(3) - p.elev[1]) + Wrap(x(4) - p.elev[2]));
    *A += p.lambda_abs * c * c.transpose();
    *b -= p.lambda_abs * c * (phi * c_norm);
  }
}

// Unknowns x = [v_O (2), eps_0, eps_1, eps_2]; residuals v_O + a_j - s_j t(eps_j),
// t(e) = (cos e, sin e), for the pods in contact, plus priors on the previous values.
// Smooth everywhere (also for a pod standing still, which pins v_O = -a_j) and without
// branch choices. The common rotation of v_O and all eps_j is unobservable while the
// vehicle translates rigidly; the priors hold it there. Gauss-Newton from v_init.
Vec5 SolveContact(const ContactProblem& p, bool with_central, const Eigen::Vector2d& v_init) {
  Vec5 x;
  x.head<2>() = v_init;
  for (int j = 0; j < 3; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    const Eigen::Vector2d c = (v_init + p.a[jj]) * (p.s[jj] < 0.0 ? -1.0 : 1.0);
    x(2 + j) = c.norm() > p.v_min ? std::atan2(c.y(), c.x()) : p.eps_prev[jj];
  }
  for (int it = 0; it < 6; ++it) {
    Mat5 A = Mat5::Zero();
    Vec5 b = Vec5::Zero();
    A(0, 0) = A(1, 1) = kPriorV * kPriorV;
    b.head<2>() = -kPriorV * kPriorV * (x.head<2>() - p.v_prev);
    for (int j = 0; j < 3; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const double e = x(2 + j);
      A(2 + j, 2 + j) += kPriorEps * kPriorEps;
      b(2 + j) -= kPriorEps * kPriorEps * Wrap(e - p.eps_prev[jj]);
      if (j == 0 && !with_central) continue;
      const Eigen::Vector2d t{std::cos(e), std::sin(e)};
      const Eigen::Vector2d r = x.head<2>() + p.a[jj] - p.s[jj] * t;
      Eigen::Matrix<double, 2, 5> J = Eigen::Matrix<double, 2, 5>::Zero();
      J.block<2, 2>(0, 0).setIdentity();
      J.col(2 + j) = -p.s[jj] * Eigen::Vector2d(-t.y(), t.x());
      // Weight: full across the track (direction), w_along along it (speed, where slip
      // enters): W = n n^T + w_along^2 t t^T.
      const Eigen::Vector2d nrm{-t.y(), t.x()};
      const double wa = p.along_weight * p.w_along[jj];
      const Eigen::Matrix2d W = nrm * nrm.transpose() + wa * wa * t * t.transpose();
      A += J.transpose() * W * J;
      b -= J.transpose() * W * r;
    }
    AddCommonRotationPrior(p, x, &A, &b);
    Vec5 dx = A.ldlt().solve(b);
    if (!dx.allFinite()) break;
    x += dx;
    if (dx.lpNorm<Eigen::Infinity>() < 1e-10) break;
  }
  return x;
}
}  // namespace

void Estimator::UpdateGamma(const hw::SensorFrame& frame, bool body_ok) {
  if (!body_ok || !frame.wheels.valid || !pods_[1].initialized || !pods_[2].initialized) return;
  ContactProblem p;
  if (!PodWheelSpeeds(frame.wheels, options_.geometry.wheel_radius_m, &p.s)) return;
  // Level heading frame H from the body's tilt.
  const AxleKinematics axles = Axles(LevelHeadingRotation(g_B_), w_B_);
  p.a = axles.a;
  p.elev = axles.elev;
  std::array<double, 3>& s = p.s;
  for (std::size_t j = 0; j < 3; ++j) s[j] += axles.pitch_speed_mps[j];
  const double v_min = options_.gamma_min_speed_mps;
  // A pod standing still still constrains v_O (v_Cj = 0); only a vehicle at rest gives
  // nothing, and then everything is held.
  if (std::max({std::abs(s[0]), std::abs(s[1]), std::abs(s[2])}) < v_min) {
    return;
  }
  if (!v_init_) {
    v_O_H_ = {0.5 * (s[1] + s[2]), 0.0};
    v_init_ = true;
  }
  // Slip shows here only as disagreement between the pods (the last solution is the
  // reference).
  for (std::size_t j = 0; j < 3; ++j) {
    const Eigen::Vector2d t{std::cos(eps_[j]), std::sin(eps_[j])};
    slip_[j] = s[j] - t.dot(v_O_H_ + p.a[j]);
    slipping_[j] = false;
  }
  p.v_min = v_min;
  p.along_weight = options_.gamma_along_weight;
  p.spread_sigma = options_.gamma_common_sigma_mps;
  const double dt_g = frame.dt_s > 0.0 && frame.dt_s < 0.5 ? frame.dt_s : 0.005;
  // Absolute level anchor (header, "Closed loop"); off for a non-positive or infinite tau.
  const double tau_level = options_.gamma_level_time_constant_s;
  p.lambda_abs = tau_level > 0.0 ? p.spread_sigma * p.spread_sigma * dt_g / tau_level : 0.0;
  p.a_mean = (p.a[0] + p.a[1] + p.a[2]) / 3.0;
  p.v_prev = v_O_H_;
  p.eps_prev = eps_;
  // End pods first (they are always down), then the central pod is in contact if its
  // wheel speed matches the speed of its axle implied by that solution.
  Vec5 x = SolveContact(p, false, v_O_H_);
  const double r0 = std::abs((x.head<2>() + p.a[0]).norm() - std::abs(s[0]));
  central_contact_ = r0 < 0.004 + 0.02 * std::abs(s[0]);
  if (central_contact_) x = SolveContact(p, true, x.head<2>());
  if (!x.allFinite()) return;
  v_O_H_ = x.head<2>();
  for (int j = 0; j < 3; ++j) {
    if (j == 0 && !central_contact_) continue;
    // The wheel-centre path over a height profile runs forward: its tangent's x
    // component is >= 0 (a riser is +-90 deg). The solve works with velocities, whose
    // direction can be backward (a pod slipping or driven in reverse), and an elevation
    // beyond +-100 deg would make gamma jump by half a turn and the model drive that
    // pod's wheels backward, which in closed loop feeds back until the rover stalls.
    double e = Wrap(x(2 + j));
    if (std::cos(e) < -0.17) e = Wrap(e + kPi);
    eps_[static_cast<std::size_t>(j)] = e;
  }
  for (std::size_t j = 0; j < 3; ++j) {
    if (j == 0 && !central_contact_) continue;
    UpdateOdometricGamma(j, p.a[j], s[j], p.elev[j], dt_g);
  }
}

// The steps of UpdateGamma are defined inline: they serve one update path, which the
// compiler can then keep as one body.

// A pod standing still keeps its path direction eps_j (held by the solver's prior), but
// its gamma still follows its own attitude.
inline void Estimator::UpdateOdometricGamma(std::size_t j, const Eigen::Vector2d& a_j, double s_j,
                                            double elev_j, double dt_g) {
  const double eps = eps_[j];
  const double meas = Wrap(elev_j - eps);
  // Uncertainty: the direction error of the axle's velocity, from what the solution
  // leaves unexplained of this pod's rolling speed (the pods disagree: slip) plus a
  // 0.01 m/s floor (0.05 while flagged slipping), over the axle's speed; held as a
  // peak that decays with 0.5 s, so that one consistent sample does not clear it.
  const Eigen::Vector2d v_C = v_O_H_ + a_j;
  const double speed = std::max(0.05, v_C.norm());
  const Eigen::Vector2d t{std::cos(eps), std::sin(eps)};
  const double resid = std::abs(t.dot(v_C) - s_j);
  const double sv = resid + (slipping_[j] ? 0.05 : 0.01);
  const double inst = std::hypot(0.01, std::min(1.0, sv / speed));
  const double decay = std::exp(-dt_g / 0.5);
  gamma_sigma_[j] = std::max(inst, decay * gamma_sigma_[j] + (1.0 - decay) * inst);
  SmoothGamma(j, meas);
}

}  // namespace rover::estimator
