// Passive-joint Kalman filters and the contact-angle observer: see the header.
#include "rover/estimator/estimator.hpp"

#include <Eigen/Geometry>
#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include "rover/common/units.hpp"
#include "rover/model/screws.hpp"
#include "rover/model/spatial.hpp"

namespace rover::estimator {
namespace {

using rover::kPi;

// The model's rotations (rover/model/spatial.hpp), under the short names used here.
constexpr auto* Rx = &model::RotX;
constexpr auto* Ry = &model::RotY;
Eigen::Matrix3d DRx(double a) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  Eigen::Matrix3d m;
  m << 0, 0, 0, 0, -s, -c, 0, c, -s;
  return m;
}
Eigen::Matrix3d DRy(double a) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  Eigen::Matrix3d m;
  m << -s, 0, c, 0, 0, 0, -c, 0, -s;
  return m;
}
// Into [-pi, pi]. std::remainder(a, 2 pi) returns a itself for |a| <= pi (the quotient
// rounds to 0; at exactly 0.5 ties go to even, 0), so the fast path is bit-identical; it
// matters because libm's remainder would be a large share of the update's time
// (docs/BENCHMARKS.md "Estimator update"), and nearly every call here is already in
// range.
double Wrap(double a) { return (a >= -kPi && a <= kPi) ? a : std::remainder(a, 2.0 * kPi); }

bool Finite(const hw::ImuSample& s) { return s.gyro_radps.allFinite() && s.accel_mps2.allFinite(); }

// Unit specific force of a plausible quasi-static accelerometer sample, or nothing.
bool UnitUp(const hw::ImuSample& s, double g, Eigen::Vector3d* u) {
  const double n = s.accel_mps2.norm();
  if (!(n > 0.5 * g && n < 1.5 * g)) return false;
  *u = s.accel_mps2 / n;
  return true;
}

// Pod angular velocity relative to the body, in P, for joint rates (MODEL.md R_BP).
Eigen::Vector3d RelativeRate(double beta, double alpha_rate, double beta_rate) {
  return {beta_rate, alpha_rate * std::cos(beta), -alpha_rate * std::sin(beta)};
}

// The rolling speed of each pod's wheels [central, front, rear], the mean of its right
// and left wheel (wheel order of rover/model/geometry.hpp) [m/s]; false when a rate is
// not finite.
bool PodWheelSpeeds(const hw::WheelEncoderSample& wheels, double wheel_radius_m,
                    std::array<double, 3>* s_mps) {
  const int wheel[3][2] = {{2, 3}, {0, 1}, {4, 5}};
  for (std::size_t j = 0; j < 3; ++j) {
    const double wr = wheels.rate_radps[static_cast<std::size_t>(wheel[j][0])];
    const double wl = wheels.rate_radps[static_cast<std::size_t>(wheel[j][1])];
    if (!std::isfinite(wr) || !std::isfinite(wl)) return false;
    (*s_mps)[j] = 0.5 * wheel_radius_m * (wr + wl);
  }
  return true;
}

// An end pod's tilt measurement: a unit "up" u_B of the body seen in P at joint angles
// (alpha, beta), h = R_BP^T u_B = Rx(beta)^T Ry(alpha)^T u_B, and its Jacobian J in
// (alpha, beta). The initial solve and both tilt updates share it.
struct TiltMeasurement {
  Eigen::Vector3d h;
  Eigen::Matrix<double, 3, 2> J;
};
inline TiltMeasurement MeasureTilt(double alpha, double beta, const Eigen::Vector3d& u_B) {
  TiltMeasurement m;
  m.h = Rx(beta).transpose() * Ry(alpha).transpose() * u_B;
  m.J.col(0) = Rx(beta).transpose() * DRy(alpha).transpose() * u_B;
  m.J.col(1) = DRx(beta).transpose() * Ry(alpha).transpose() * u_B;
  return m;
}

// A measured unit vector u_P against the tilt measurement m, in the tangent plane of h:
// the innovation and its Jacobian in the pod filter's state [alpha, beta, rates]. The
// radial part of the difference of two unit vectors is second order (1 - cos) and
// would fail a linear gate.
struct TangentInnovation {
  Eigen::Vector2d nu;
  Eigen::Matrix<double, 2, 4> H;
};
inline TangentInnovation InTangentPlane(const TiltMeasurement& m, const Eigen::Vector3d& u_P) {
  Eigen::Matrix<double, 3, 4> H = Eigen::Matrix<double, 3, 4>::Zero();
  H.leftCols<2>() = m.J;
  const Eigen::Vector3d e1 = m.h.unitOrthogonal();
  const Eigen::Vector3d e2 = m.h.cross(e1);
  Eigen::Matrix<double, 2, 3> E;
  E.row(0) = e1.transpose();
  E.row(1) = e2.transpose();
  return {E * u_P, E * H};
}

// R_HB of the level heading frame H, from the unit "up" seen in B (the body's tilt).
inline Eigen::Matrix3d LevelHeadingRotation(const Eigen::Vector3d& up_B) {
  const double pitch = std::atan2(-up_B.x(), std::hypot(up_B.y(), up_B.z()));
  const double roll = std::atan2(up_B.y(), up_B.z());
  return Ry(pitch) * Rx(roll);
}

}  // namespace

Estimator::Estimator(EstimatorOptions options) : options_(std::move(options)) { Reset(); }

void Estimator::Reset() {
  for (PodFilter& f : pods_) f = PodFilter{};
  g_B_ = Eigen::Vector3d::UnitZ();
  u_B_raw_ = Eigen::Vector3d::UnitZ();
  raw_body_ok_ = false;
  w_P_prev_ok_ = {false, false, false};
  pod_gyro_ok_ = {false, false, false};
  body_tilt_init_ = false;
  v_O_H_.setZero();
  v_init_ = false;
  v_I_.setZero();
  xi_.setZero();
  Pi_.setIdentity();
  g_I_ = Eigen::Vector3d::UnitZ();
  acc_lp_.setZero();
  inertial_init_ = false;
  slip_ = {0.0, 0.0, 0.0};
  slipping_ = {false, false, false};
  gamma_sigma_ = {0.5, 0.5, 0.5};
  common_var_m2ps2_ = 0.0;
  gamma_sigma_init_ = false;
  gamma_ = {0.0, 0.0, 0.0};
  eps_ = {0.0, 0.0, 0.0};
  central_contact_ = true;
  ResetTrace();
  out_ = EstimatorOutput{};
}

void Estimator::ResetTrace() {
  for (auto& ring : trace_) ring.fill(TraceBin{});
  track_x_m_ = 0.0;
  heading_rad_ = 0.0;
  rest_time_s_ = 0.0;
  ClearTraceAnchors();
}

inline void Estimator::ClearTraceAnchors() {
  trace_anchored_ = {false, false, false};
  trace_found_ = {false, false, false};
}

void Estimator::RecordTrace(std::size_t pod, double x_m, double eps) {
  const auto index = static_cast<long>(std::floor(x_m / kTraceBinM));
  TraceBin& b = trace_[pod][static_cast<std::size_t>(((index % kTraceBins) + kTraceBins) % kTraceBins)];
  if (b.index != index) {
    b = TraceBin{};
    b.index = index;
    b.eps_min = b.eps_max = eps;
  }
  b.eps_min = std::min(b.eps_min, eps);
  b.eps_max = std::max(b.eps_max, eps);
  b.eps_sum += eps;
  // The heading of the bin's latest sample: a bin re-traced after a turn is judged by
  // the heading it was traced at last.
  b.heading_rad = heading_rad_;
  ++b.n;
}

bool Estimator::TracedDirection(std::size_t pod, double x_m, double* eps) const {
  const double w = options_.trace_window_m;
  const auto lo = static_cast<long>(std::floor((x_m - w) / kTraceBinM));
  const auto hi = static_cast<long>(std::floor((x_m + w) / kTraceBinM));
  if (hi - lo + 1 > kTraceBins) return false;
  double e_min = std::numeric_limits<double>::infinity();
  double e_max = -e_min;
  double sum = 0.0;
  int n = 0;
  for (long i = lo; i <= hi; ++i) {
    const TraceBin& b = trace_[pod][static_cast<std::size_t>(((i % kTraceBins) + kTraceBins) % kTraceBins)];
    // Every bin of the window traced (a gap is ground nobody saw) at the current heading.
    if (b.index != i || b.n == 0) return false;
    if (std::abs(Wrap(b.heading_rad - heading_rad_)) > options_.trace_heading_tolerance_rad) return false;
    e_min = std::min(e_min, b.eps_min);
    e_max = std::max(e_max, b.eps_max);
    if (e_max - e_min > options_.trace_uniform_rad) return false;
    sum += b.eps_sum;
    n += b.n;
  }
  *eps = sum / n;
  return true;
}

template <int M>
bool Estimator::Correct(PodFilter& f, const Eigen::Matrix<double, M, 1>& innovation,
                        const Eigen::Matrix<double, M, 4>& H, const Eigen::Matrix<double, M, M>& R) {
  const Eigen::Matrix<double, M, M> S = H * f.P * H.transpose() + R;
  const Eigen::Matrix<double, M, M> S_inv = S.inverse();
  const double d2 = innovation.dot(S_inv * innovation);
  if (!(d2 <= options_.gate_chi2[static_cast<std::size_t>(M - 1)])) {
    ++out_.gated_updates;
    return false;
  }
  const Eigen::Matrix<double, 4, M> K = f.P * H.transpose() * S_inv;
  f.x += K * innovation;
  const Mat4 I_KH = Mat4::Identity() - K * H;
  f.P = I_KH * f.P * I_KH.transpose() + K * R * K.transpose();  // Joseph form
  f.P = 0.5 * (f.P + f.P.transpose());
  return true;
}

void Estimator::InitPod(int j, const hw::SensorFrame& frame, const Eigen::Vector3d& u_B) {
  PodFilter& f = pods_[static_cast<std::size_t>(j)];
  const double s0 = options_.initial_sigma_rad;
  const double sr = options_.initial_rate_sigma_radps;
  f.P = Eigen::Vector4d(s0 * s0, s0 * s0, sr * sr, sr * sr).asDiagonal();
  f.x.setZero();
  if (options_.initial_guess) {
    const model::EndPodAngles& a = options_.initial_guess->end_pod(j);
    f.x(0) = a.alpha_rad;
    f.x(1) = a.beta_rad;
    f.initialized = true;
    return;
  }
  const hw::JointEncoderSample& enc = frame.pod_joints(j);
  if (options_.use_joint_encoders && enc.valid && std::isfinite(enc.alpha_rad) &&
      std::isfinite(enc.beta_rad)) {
    f.x(0) = enc.alpha_rad;
    f.x(1) = enc.beta_rad;
    f.initialized = true;
    return;
  }
  Eigen::Vector3d u_P = Eigen::Vector3d::UnitZ();
  const hw::ImuSample& imu = frame.pod_imu(j);
  if (!imu.valid || !Finite(imu) || !UnitUp(imu, options_.geometry.gravity_mps2, &u_P)) return;
  // Solve R_BP(alpha, beta)^T u_B = u_P by Gauss-Newton from zero.
  Eigen::Vector2d ab = Eigen::Vector2d::Zero();
  for (int it = 0; it < 10; ++it) {
    const TiltMeasurement m = MeasureTilt(ab(0), ab(1), u_B);
    const Eigen::Matrix2d A = m.J.transpose() * m.J + 1e-9 * Eigen::Matrix2d::Identity();
    ab += A.inverse() * (m.J.transpose() * (u_P - m.h));
  }
  if (!ab.allFinite()) return;
  f.x(0) = Wrap(ab(0));
  f.x(1) = Wrap(ab(1));
  f.initialized = true;
}

void Estimator::UpdatePod(int j, const hw::SensorFrame& frame, double dt, bool body_ok,
                          const Eigen::Vector3d& u_B) {
  const auto jj = static_cast<std::size_t>(j);
  PodFilter& f = pods_[jj];
  const hw::ImuSample& imu = frame.pod_imu(j);
  const double g = options_.geometry.gravity_mps2;
  Eigen::Vector3d u_P = Eigen::Vector3d::UnitZ();
  const bool pod_ok = imu.valid && Finite(imu) && UnitUp(imu, g, &u_P);
  imu_ok_[jj] = pod_ok;
  // A gyro sample is good whatever its accelerometer reads: at an impact (a wheel
  // meeting a riser) the specific force fails the tilt plausibility test while the pod
  // turns fastest.
  const bool pod_gyro_ok = imu.valid && Finite(imu);
  pod_gyro_ok_[jj] = pod_gyro_ok;
  // The previous pod gyro sample, if the last frame had a valid one (angular
  // acceleration for the tilt update).
  const bool prev_gyro_ok = w_P_prev_ok_[jj] && pod_gyro_ok;
  if (pod_gyro_ok) {
    w_P_prev_[jj] = w_P_[jj];
    w_P_[jj] = imu.gyro_radps;
  }
  w_P_prev_ok_[jj] = pod_gyro_ok;
  if (!f.initialized) {
    if (body_ok || options_.initial_guess) InitPod(j, frame, u_B);
    if (!f.initialized) return;
  }
  if (dt > 0.0) PredictPod(f, dt);

  const double alpha = f.x(0);
  const double beta = f.x(1);
  const Eigen::Matrix3d R_BP = model::PodRotation({alpha, beta, 0.0});
  const double dt_noise = dt > 0.0 ? dt : 0.005;
  if (body_gyro_ok_ && body_tilt_init_) CorrectPodRates(f, imu, pod_gyro_ok, R_BP, dt, dt_noise);

  // The absolute references: the tilt (with the motion model or gravity-only) and the
  // joint encoders.
  bool absolute_rejected = false;
  bool absolute_tried = false;
  if (options_.tilt_motion_model && body_ok && pod_ok && raw_body_ok_) {
    absolute_tried = true;
    absolute_rejected = !CorrectTiltMotion(j, f, imu, R_BP, prev_gyro_ok, dt, dt_noise);
  } else if (body_ok && pod_ok) {
    absolute_tried = true;
    absolute_rejected = !CorrectTiltGravity(f, u_P, dt_noise);
  }
  // Optional joint encoders.
  const hw::JointEncoderSample& enc = frame.pod_joints(j);
  if (options_.use_joint_encoders && enc.valid && std::isfinite(enc.alpha_rad) &&
      std::isfinite(enc.beta_rad)) {
    absolute_tried = true;
    absolute_rejected = !CorrectJoints(f, enc) && absolute_rejected;
  }
  if (absolute_tried) {
    f.rejected_in_a_row = absolute_rejected ? f.rejected_in_a_row + 1 : 0;
    if (f.rejected_in_a_row > options_.gate_reset_after) {
      // The absolute references keep disagreeing: the filter is wrong, not the sensors.
      const double s0 = options_.gate_reset_sigma_rad;
      f.P(0, 0) += s0 * s0;
      f.P(1, 1) += s0 * s0;
      f.rejected_in_a_row = 0;
    }
  }
  f.x(0) = Wrap(f.x(0));
  f.x(1) = Wrap(f.x(1));
}

// The steps of UpdatePod, UpdateGamma and UpdateGammaInertial are defined inline: each
// serves one update path, which the compiler can then keep as one body.

// Predict: constant rate, Gauss-Markov rates.
inline void Estimator::PredictPod(PodFilter& f, double dt) const {
  const double tau = options_.rate_time_constant_s;
  const double phi = std::exp(-dt / tau);
  Mat4 F = Mat4::Identity();
  F(0, 2) = F(1, 3) = tau * (1.0 - phi);
  F(2, 2) = F(3, 3) = phi;
  const double q = options_.rate_process_density * options_.rate_process_density;
  Mat4 Q = Mat4::Zero();
  Q(0, 0) = Q(1, 1) = q * dt * dt * dt / 3.0;
  Q(0, 2) = Q(2, 0) = Q(1, 3) = Q(3, 1) = q * dt * dt / 2.0;
  Q(2, 2) = Q(3, 3) = q * dt;
  f.x = F * f.x;
  f.P = F * f.P * F.transpose() + Q;
}

// Rates: relative gyro rates (pod_gyro_ok: at an impact the dropout pseudo-measurement,
// the pod keeping its world attitude, is wrong), or the dropout pseudo-measurement.
// R_BP is the pod's attitude after the prediction, whose beta is f.x(1) on entry.
inline void Estimator::CorrectPodRates(PodFilter& f, const hw::ImuSample& imu, bool pod_gyro_ok,
                                       const Eigen::Matrix3d& R_BP, double dt, double dt_noise) {
  const double beta = f.x(1);
  Eigen::Vector3d w_rel;
  double sigma2 = 0.0;
  if (pod_gyro_ok) {
    w_rel = imu.gyro_radps - R_BP.transpose() * w_B_;
    const double sg = options_.gyro_noise_density_radps_rthz / std::sqrt(dt_noise);
    sigma2 = 2.0 * sg * sg + 2.0 * 1e-6;  // two gyros' noise plus their biases
  } else {
    // Honest uncertainty: nothing measures the pod's attitude now, and the ground under
    // it may tilt it at any time.
    const double q = options_.dropout_angle_density * options_.dropout_angle_density * dt;
    f.P(0, 0) += q;
    f.P(1, 1) += q;
    const Eigen::Vector3d w_vert = w_B_.dot(g_B_) * g_B_;
    w_rel = -R_BP.transpose() * (w_B_ - w_vert);
    sigma2 = options_.dropout_pseudo_sigma_radps * options_.dropout_pseudo_sigma_radps;
  }
  const Eigen::Vector2d z{w_rel.y() * std::cos(beta) - w_rel.z() * std::sin(beta), w_rel.x()};
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H(0, 2) = 1.0;
  H(1, 3) = 1.0;
  const Eigen::Vector2d nu = z - f.x.tail<2>();
  Correct<2>(f, nu, H, sigma2 * Eigen::Matrix2d::Identity());
}

// Tilt, with the motion model (the default): both IMUs see the same specific force
// (gravity plus the vehicle's common acceleration) apart from the relative
// acceleration of their points, so the pod's specific force, corrected for its
// centripetal part, is compared with the body's sample of the same instant.
inline bool Estimator::CorrectTiltMotion(int j, PodFilter& f, const hw::ImuSample& imu,
                                         const Eigen::Matrix3d& R_BP, bool prev_gyro_ok, double dt,
                                         double dt_noise) {
  const double g = options_.geometry.gravity_mps2;
  const double sa = options_.accel_noise_density_mps2_rthz / std::sqrt(dt_noise) / g;
  // p_C - p_O = R_WB p_OJ + R_WP p_JC, so in P the relative acceleration is
  // w_dot x p_JC + w x (w x p_JC) (w: the pod's own gyro) plus the body's rotation
  // over p_OJ (zero for the default geometry). The centripetal parts are removed; the
  // angular acceleration (a differenced gyro, too noisy to subtract) and a difference
  // of the two magnitudes (a contact event felt differently by pod and body) widen
  // the measurement's sigma.
  const Eigen::Vector3d& p_JC = options_.geometry.end_pod(j).p_JC_P;
  const Eigen::Vector3d& p_OJ = options_.geometry.end_pod(j).p_OJ_B;
  const Eigen::Vector3d& w_P = imu.gyro_radps;
  const Eigen::Vector3d f_P =
      imu.accel_mps2 - w_P.cross(w_P.cross(p_JC)) - R_BP.transpose() * w_B_.cross(w_B_.cross(p_OJ));
  const double sg = options_.gyro_noise_density_radps_rthz / std::sqrt(dt_noise);
  const double dw = dt > 0.0 && prev_gyro_ok ? (w_P - w_P_prev_[static_cast<std::size_t>(j)]).norm() : 0.0;
  const double w_dot = std::max(0.0, dw - 4.0 * sg) / dt_noise;
  const double rel = (w_dot * p_JC.norm() + std::abs(f_P.norm() - raw_body_norm_)) / g;
  const double sigma2 =
      2.0 * sa * sa + options_.tilt_bias_sigma_rad * options_.tilt_bias_sigma_rad + rel * rel;
  const TangentInnovation t = InTangentPlane(MeasureTilt(f.x(0), f.x(1), u_B_raw_), f_P.normalized());
  return Correct<2>(f, t.nu, t.H, sigma2 * Eigen::Matrix2d::Identity());
}

// Gravity-only model: the same gravity seen by both IMUs.
inline bool Estimator::CorrectTiltGravity(PodFilter& f, const Eigen::Vector3d& u_P, double dt_noise) {
  const double g = options_.geometry.gravity_mps2;
  const double sa = options_.accel_noise_density_mps2_rthz / std::sqrt(dt_noise) / g;
  const double sigma2 = 1.5 * sa * sa + options_.tilt_bias_sigma_rad * options_.tilt_bias_sigma_rad;
  const TangentInnovation t = InTangentPlane(MeasureTilt(f.x(0), f.x(1), g_B_), u_P);
  return Correct<2>(f, t.nu, t.H, sigma2 * Eigen::Matrix2d::Identity());
}

inline bool Estimator::CorrectJoints(PodFilter& f, const hw::JointEncoderSample& enc) {
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H(0, 0) = 1.0;
  H(1, 1) = 1.0;
  const Eigen::Vector2d nu{Wrap(enc.alpha_rad - f.x(0)), Wrap(enc.beta_rad - f.x(1))};
  const double s = options_.joint_encoder_sigma_rad;
  return Correct<2>(f, nu, H, s * s * Eigen::Matrix2d::Identity());
}

// Both contact-angle designs need, per pod j (central, front, rear), in the level
// heading frame H: the velocity of the axle midpoint Cj relative to O,
// a_j = R_HB (w_B x p_OCj + w_rel_j x p_JCj) (sagittal components; w_rel_j the pod's
// rotation relative to the body, from the joint filter, in B; zero for the central pod,
// which is rigid with the body), the elevation of the pod's x axis, and the term the
// pod's own pitch rate adds to its wheels' rolling speed (a wheel rolls by its absolute
// rotation, encoder rate plus the pod's pitch rate).
Estimator::AxleKinematics Estimator::Axles(const Eigen::Matrix3d& R_HB, const Eigen::Vector3d& w_B) const {
  const model::Geometry& geo = options_.geometry;
  AxleKinematics k;
  {
    const Eigen::Vector3d v = R_HB * w_B.cross(geo.p_OC0_B);
    k.a[0] = {v.x(), v.z()};
    k.elev[0] = std::asin(std::clamp(R_HB(2, 0), -1.0, 1.0));
    k.pitch_speed_mps[0] = geo.wheel_radius_m * (R_HB * w_B).y();
    const Eigen::Vector3d p = R_HB * geo.p_OC0_B;
    k.x_m[0] = p.x();
    k.z_m[0] = p.z();
  }
  for (int j = 1; j <= 2; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    const Vec4& x = pods_[jj].x;
    const Eigen::Matrix3d R_BP = model::PodRotation({x(0), x(1), 0.0});
    const Eigen::Vector3d& p_JC = geo.end_pod(j).p_JC_P;
    const Eigen::Vector3d p_OC = geo.end_pod(j).p_OJ_B + R_BP * p_JC;
    // The pod's rotation relative to the body as this frame's two gyros measure it; the
    // joint filter's rate only when the pod IMU is out. The filter's rate lags a step
    // change by a few samples: when a riser under the central pod pitches the body at
    // once while an end pod rolls on, that lag would turn the end axle's velocity, and
    // so its gamma, far off for one cycle (docs/ESTIMATOR.md).
    const Eigen::Vector3d w_rel_B = pod_gyro_ok_[jj] && body_gyro_ok_
                                        ? Eigen::Vector3d(R_BP * w_P_[jj] - w_B)
                                        : Eigen::Vector3d(R_BP * RelativeRate(x(1), x(2), x(3)));
    const Eigen::Vector3d v = R_HB * (w_B.cross(p_OC) + w_rel_B.cross(R_BP * p_JC));
    k.a[jj] = {v.x(), v.z()};
    const Eigen::Matrix3d R_HP = R_HB * R_BP;
    k.elev[jj] = std::asin(std::clamp(R_HP(2, 0), -1.0, 1.0));
    k.pitch_speed_mps[jj] = geo.wheel_radius_m * (R_HB * (w_B + w_rel_B)).y();
    const Eigen::Vector3d p = R_HB * p_OC;
    k.x_m[jj] = p.x();
    k.z_m[jj] = p.z();
  }
  return k;
}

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

inline void Estimator::SmoothGamma(std::size_t j, double meas) {
  const double diff = Wrap(meas - gamma_[j]);
  gamma_[j] =
      std::abs(diff) > options_.gamma_jump_rad ? meas : Wrap(gamma_[j] + options_.gamma_smoothing * diff);
}

namespace {
// The reported gamma 1-sigma with the inertial velocity (docs/ESTIMATOR.md "Slip and
// uncertainty"). The vertical velocity (the common rotation of every axle's path) is
// observed only by the level anchor and at rest; the wheel speeds, whose slip inside the
// slip gate is correlated over seconds, are not counted for it. Its variance grows at
// the drift seen while no anchor holds (accelerometer bias and the slip that the wheel
// fusion lets through; docs/BENCHMARKS.md "Which cycles miss the no-slip rates") ...
constexpr double kCommonDriftVar = 0.03 * 0.03;  // [m^2/s^3]
// ... from the zero-velocity update's sigma at rest.
constexpr double kCommonRestVar = 0.003 * 0.003;  // [m^2/s^2]
// The axle speed a direction is judged at: a velocity error e turns the path direction
// by e / speed, but the slip that the model's rates on it cause is about e whatever the
// speed, so below this speed (a start, the degraded speed) slowing down would only
// raise the figure, not the error the vehicle can act on.
constexpr double kSigmaSpeedFloorMps = 0.15;
// Peak hold of the figure (decay time constant) so that it does not flicker per sample.
constexpr double kSigmaHoldS = 0.3;
}  // namespace

// The inertial design (docs/ESTIMATOR.md "Inertial velocity"): the axle midpoint Cj stays
// on its wheel-centre path whatever the wheels slip, so v_Cj = v_O + a_j is along the
// path's tangent; with v_O from the IMU (fused with the wheel speeds of the pods that
// do not slip), every moving pod's path direction is the direction of v_O + a_j.
void Estimator::UpdateGammaInertial(const hw::SensorFrame& frame, double dt) {
  const hw::ImuSample& imu = frame.body_imu;
  std::array<double, 3> s{};
  // A frame without the velocity update also leaves a gap in the trace's along-track
  // coordinate (the rover moves on): the trace is forgotten rather than misregistered.
  if (!imu.valid || !Finite(imu) || !frame.wheels.valid || !pods_[1].initialized || !pods_[2].initialized ||
      !body_tilt_init_ || !PodWheelSpeeds(frame.wheels, options_.geometry.wheel_radius_m, &s)) {
    ResetTrace();
    return;
  }
  const Eigen::Vector3d& w_B = imu.gyro_radps;
  if (!inertial_init_) {
    InitInertial(s);
  } else if (dt > 0.0) {
    // Gyro-propagated attitude: no accelerometer in the short term, so that neither an
    // acceleration nor an impact tilts the frame the specific force is integrated in.
    g_I_ -= dt * w_B.cross(g_I_);
    g_I_.normalize();
  }
  const Eigen::Matrix3d R_HB = LevelHeadingRotation(g_I_);
  const AxleKinematics axles = Axles(R_HB, w_B);
  for (std::size_t j = 0; j < 3; ++j) s[j] += axles.pitch_speed_mps[j];

  const Eigen::Vector2d v_prev = xi_.head<2>();
  if (dt > 0.0) PredictInertial(imu, R_HB, dt);
  const double v_min = options_.gamma_min_speed_mps;
  const bool at_rest =
      std::max({std::abs(s[0]), std::abs(s[1]), std::abs(s[2])}) < 0.5 * v_min && w_B.norm() < 0.02;
  ClearTraceAnchors();
  if (at_rest) {
    ZeroVelocityUpdate();
    rest_time_s_ += dt;
    if (rest_time_s_ > options_.trace_reset_after_rest_s) ResetTrace();
  } else {
    rest_time_s_ = 0.0;
    FuseWheelSpeeds(axles, s);
    ApplyLevelAnchor(axles);
    if (options_.terrain_trace) ApplyTraceAnchor(axles);
  }
  if (dt > 0.0) CorrectInertialAttitude(imu, v_prev, dt);
  central_contact_ = !slipping_[0];
  v_O_H_ = xi_.head<2>();
  v_I_ = xi_.head<2>();
  v_init_ = true;
  const double dt_g = dt > 0.0 ? dt : 0.005;
  const Eigen::Matrix2d Pv = Pi_.block<2, 2>(0, 0);
  for (std::size_t j = 0; j < 3; ++j) UpdateInertialGamma(j, axles, Pv, dt_g);
  gamma_sigma_init_ = true;
  if (options_.terrain_trace && !at_rest && xi_(0) > 0.5 * v_min) RecordPlaneTrace(axles);
}

// The attitude from the complementary filter's first samples (at rest: exact up to the
// accelerometer bias); the velocity from the wheels (zero from rest).
inline void Estimator::InitInertial(const std::array<double, 3>& s) {
  g_I_ = g_B_;
  xi_.setZero();
  xi_(0) = 0.5 * (s[1] + s[2]);
  Pi_.setZero();
  Pi_(0, 0) = Pi_(1, 1) = 0.05 * 0.05;
  Pi_(2, 2) = Pi_(3, 3) = 0.03 * 0.03;
  acc_lp_.setZero();
  common_var_m2ps2_ = Pi_(1, 1);
  inertial_init_ = true;
}

// Predict: the body IMU sits at O, so its specific force in H minus gravity is O's
// acceleration (sagittal components; a turn's centripetal part is lateral). Impacts
// are integrated like any sample: the velocity change they carry is exact.
inline void Estimator::PredictInertial(const hw::ImuSample& imu, const Eigen::Matrix3d& R_HB, double dt) {
  const Eigen::Vector3d f_H = R_HB * imu.accel_mps2;
  const Eigen::Vector2d a_H{f_H.x(), f_H.z() - options_.geometry.gravity_mps2};
  xi_.head<2>() += dt * (a_H - xi_.tail<2>());
  Mat4 F = Mat4::Identity();
  F(0, 2) = F(1, 3) = -dt;
  Pi_ = F * Pi_ * F.transpose();
  const double qa = options_.inertial_accel_density * options_.inertial_accel_density * dt;
  const double qb = options_.inertial_bias_density * options_.inertial_bias_density * dt;
  Pi_(0, 0) += qa;
  Pi_(1, 1) += qa;
  Pi_(2, 2) += qb;
  Pi_(3, 3) += qb;
  common_var_m2ps2_ += kCommonDriftVar * dt;
  // The terrain trace's coordinates: along-track position of O (the fused horizontal
  // velocity, well observed by the wheels) and the heading (for "still straight").
  track_x_m_ += dt * xi_(0);
  heading_rad_ = Wrap(heading_rad_ + dt * (R_HB * imu.gyro_radps).z());
}

// Scalar Kalman update of the inertial filter with h = H x.
inline void Estimator::CorrectInertial(const Vec4& H, double nu, double r2) {
  const Vec4 PH = Pi_ * H;
  const double S = H.dot(PH) + r2;
  const Vec4 K = PH / S;
  xi_ += K * nu;
  Pi_ -= K * PH.transpose();
  Pi_ = 0.5 * (Pi_ + Pi_.transpose());
}

inline Eigen::Vector2d Estimator::AxleTangent(const AxleKinematics& axles, std::size_t j,
                                              double* speed) const {
  const Eigen::Vector2d v_C = xi_.head<2>() + axles.a[j];
  *speed = v_C.norm();
  Eigen::Vector2d t =
      *speed > 1e-6 ? Eigen::Vector2d(v_C / *speed) : Eigen::Vector2d(std::cos(eps_[j]), std::sin(eps_[j]));
  // Wheel-centre paths over a height profile run forward (a riser is +-90 deg).
  if (t.x() < -0.17) t = -t;
  return t;
}

// Wheels stopped and nothing turning: the vehicle stands (zero-velocity update; it is
// also what teaches the filter its acceleration bias before the start).
inline void Estimator::ZeroVelocityUpdate() {
  const double r2 = 0.003 * 0.003;
  for (int i = 0; i < 2; ++i) {
    Vec4 H = Vec4::Zero();
    H(i) = 1.0;
    CorrectInertial(H, -xi_(i), r2);
  }
  common_var_m2ps2_ = kCommonRestVar;
  slip_ = {0.0, 0.0, 0.0};
  slipping_ = {false, false, false};
}

// Slip test of every pod against the inertial prediction of its axle's speed along its
// path (threshold widened by the prediction's own sigma, so that a drifting reference
// does not flag rolling pods); then the wheel speeds of the pods that roll correct the
// filter. When every pod disagrees (the rover blocked at a riser, all wheels spinning),
// the inertial prediction carries on alone.
inline void Estimator::FuseWheelSpeeds(const AxleKinematics& axles, const std::array<double, 3>& s) {
  const std::array<Eigen::Vector2d, 3>& a = axles.a;
  const double r2 = options_.wheel_speed_sigma_mps * options_.wheel_speed_sigma_mps;
  for (std::size_t j = 0; j < 3; ++j) {
    double speed = 0.0;
    const Eigen::Vector2d t = AxleTangent(axles, j, &speed);
    const double pred = t.dot(xi_.head<2>() + a[j]);
    const double sig = std::sqrt(std::max(0.0, t.dot(Pi_.block<2, 2>(0, 0) * t)));
    slip_[j] = s[j] - pred;
    slipping_[j] = std::abs(slip_[j]) >
                   options_.slip_threshold_mps + options_.slip_fraction * std::abs(s[j]) + 3.0 * sig;
  }
  for (std::size_t j : {std::size_t{1}, std::size_t{2}, std::size_t{0}}) {
    if (slipping_[j]) continue;
    double speed = 0.0;
    const Eigen::Vector2d t = AxleTangent(axles, j, &speed);
    Vec4 H = Vec4::Zero();
    H.head<2>() = t;
    CorrectInertial(H, s[j] - t.dot(xi_.head<2>() + a[j]), r2);
  }
}

// Weak anchor of what the wheel speeds cannot see while the vehicle translates rigidly
// (the common rotation, i.e. the vertical velocity that the accelerometer bias drifts):
// an end pod moving within the gate of its own x axis is taken as parallel to its
// ground. A pod on an edge or up a riser is outside the gate.
// An end pod's x axis is parallel to its ground only where the ground under it and
// under the central pod (which carries O) is one plane; a height or slope change
// between them (a ramp's foot, a plank under one side, rough ground) tilts the pod
// by a few degrees, inside the gate, and biases the anchor. Two signs of that, both
// from the sensors alone:
//  * the kink between the end pods (the difference of their x-axis elevations): on
//    one plane both are parallel to it and so to each other. The anchor's variance
//    grows with it. A kink beyond `inertial_anchor_kink_max_rad` is one pod up a
//    riser or on a step's top, which the gate already leaves out, and the other
//    pod's ground is usually the central pod's: full weight there;
//  * (below that kink) the pod's path direction against the central pod's: on one
//    plane all axles move in parallel. The angle between the two directions does not
//    depend on the common rotation the anchor is there to fix (both turn with it).
inline void Estimator::ApplyLevelAnchor(const AxleKinematics& axles) {
  const std::array<Eigen::Vector2d, 3>& a = axles.a;
  const std::array<double, 3>& elev = axles.elev;
  const double v_min = options_.gamma_min_speed_mps;
  const double kink = std::abs(Wrap(elev[1] - elev[2]));
  const bool kinked = kink >= options_.inertial_anchor_kink_max_rad;
  const double kr = kinked ? 0.0 : kink / options_.inertial_anchor_kink_rad;
  const double ra = options_.inertial_anchor_sigma_mps * options_.inertial_anchor_sigma_mps * (1.0 + kr * kr);
  double speed0 = 0.0;
  const Eigen::Vector2d t0 = AxleTangent(axles, 0, &speed0);
  const bool central_path = !kinked && speed0 > v_min && !slipping_[0];
  for (std::size_t j : {std::size_t{1}, std::size_t{2}}) {
    const Eigen::Vector2d v_C = xi_.head<2>() + a[j];
    const double speed = v_C.norm();
    if (speed < v_min) continue;
    if (central_path) {
      double speed_j = 0.0;
      const Eigen::Vector2d tj = AxleTangent(axles, j, &speed_j);
      const double cross = t0.x() * tj.y() - t0.y() * tj.x();
      if (std::abs(std::atan2(cross, t0.dot(tj))) > options_.inertial_anchor_path_gate_rad) continue;
    }
    const Eigen::Vector2d n{-std::sin(elev[j]), std::cos(elev[j])};
    const double dn = n.dot(v_C);
    if (std::abs(dn) > std::sin(options_.inertial_anchor_gate_rad) * speed) continue;
    Vec4 H = Vec4::Zero();
    H.head<2>() = n;
    CorrectInertial(H, -dn, ra);
    // The same information on the common rotation alone (n.y of it is vertical).
    const double r_up = ra / std::max(1e-3, n.y() * n.y());
    common_var_m2ps2_ = common_var_m2ps2_ * r_up / (common_var_m2ps2_ + r_up);
  }
}

// Terrain-trace anchor (docs/ESTIMATOR.md "The terrain trace"): the central and the
// rear pod roll over the ground the pods ahead traced; where that trace is uniform
// over the window around the following axle (never at a riser or an edge, where a
// registration error would give a wrong direction), the axle's velocity lies along
// the traced tangent whatever its wheels slip. This holds the common rotation where
// no level anchor does (the central pod climbing: the rear pod on the bottom).
inline void Estimator::ApplyTraceAnchor(const AxleKinematics& axles) {
  const double rt = options_.trace_sigma_mps * options_.trace_sigma_mps;
  for (std::size_t j : {std::size_t{0}, std::size_t{2}}) {
    const double x_j = track_x_m_ + axles.x_m[j];
    double eps_t = 0.0;
    // The front pod's trace first; the rear pod also follows the central pod's.
    if (!TracedDirection(1, x_j, &eps_t) && !(j == 2 && TracedDirection(0, x_j, &eps_t))) continue;
    trace_found_[j] = true;
    trace_eps_[j] = eps_t;
    const Eigen::Vector2d n{-std::sin(eps_t), std::cos(eps_t)};
    const double dn = n.dot(xi_.head<2>() + axles.a[j]);
    Vec4 H = Vec4::Zero();
    H.head<2>() = n;
    // Gated (chi-square, 1 dof, and an absolute bound): a pod that is not on the
    // traced ground after all (the central pod lifted off, a wrong registration, an
    // impact sample) does not pull the filter. The absolute bound keeps a slow axle's
    // direction from being turned by one large, strongly weighted correction (a
    // single-cycle gamma spike of the front pod at a riser).
    if (dn * dn > options_.gate_chi2[0] * (H.dot(Pi_ * H) + rt) || std::abs(dn) > options_.trace_gate_mps) {
      continue;
    }
    CorrectInertial(H, -dn, rt);
    // Like the level anchor, it informs the common rotation (gamma sigma).
    const double r_up = rt / std::max(1e-3, n.y() * n.y());
    common_var_m2ps2_ = common_var_m2ps2_ * r_up / (common_var_m2ps2_ + r_up);
    trace_anchored_[j] = true;
  }
}

// The accelerometer corrects the inertial attitude only slowly, and only while the
// specific force is g and the fused velocity steady (no motion acceleration to take
// for a tilt); the bias states absorb the rest (g times the tilt error).
inline void Estimator::CorrectInertialAttitude(const hw::ImuSample& imu, const Eigen::Vector2d& v_prev,
                                               double dt) {
  const double g = options_.geometry.gravity_mps2;
  const Eigen::Vector2d acc = (xi_.head<2>() - v_prev) / dt;
  acc_lp_ += std::min(1.0, dt / 0.2) * (acc - acc_lp_);
  const double fn = imu.accel_mps2.norm();
  if (std::abs(fn - g) < 0.02 * g && acc_lp_.norm() < 0.05 && imu.gyro_radps.norm() < 0.05) {
    const double k = std::min(1.0, dt / options_.inertial_tilt_time_constant_s);
    g_I_ = ((1.0 - k) * g_I_ + k * imu.accel_mps2 / fn).normalized();
  }
}

inline void Estimator::UpdateInertialGamma(std::size_t j, const AxleKinematics& axles,
                                           const Eigen::Matrix2d& Pv, double dt_g) {
  double speed = 0.0;
  const Eigen::Vector2d t = AxleTangent(axles, j, &speed);
  const Eigen::Vector2d n{-t.y(), t.x()};
  const double sig_n = std::sqrt(std::max(0.0, n.dot(Pv * n)));
  // A pod moving faster than its velocity's uncertainty: its path direction is the
  // direction of its axle's velocity; otherwise (the rover standing, all wheels
  // spinning) the direction is undefined and held.
  if (speed > std::max(options_.gamma_min_speed_mps, 3.0 * sig_n)) eps_[j] = std::atan2(t.y(), t.x());
  // Over uniform traced ground the pod's path is the trace: its direction is absolute
  // (the chord's attitude), where the axle velocity's direction carries the slow axle's
  // noise (the rear pod while the central pod climbs) and the impacts' bounces.
  if (options_.trace_holds_gamma && trace_found_[j]) eps_[j] = trace_eps_[j];
  const double meas = Wrap(axles.elev[j] - eps_[j]);
  UpdateInertialGammaSigma(j, n, speed, Pv, dt_g);
  SmoothGamma(j, meas);
}

// Across the path: the common rotation's uncertainty (vertical velocity, projected on
// the path normal), the filter's forward-velocity uncertainty (which turns a steep
// path: a pod on a riser), and a margin. Not the filter's full covariance: tuned for
// robustness (a wide wheel-speed sigma and bias walk), it overstates the error across
// every path several times over.
inline void Estimator::UpdateInertialGammaSigma(std::size_t j, const Eigen::Vector2d& n, double speed,
                                                const Eigen::Matrix2d& Pv, double dt_g) {
  const double sv = std::hypot(std::sqrt(common_var_m2ps2_) * std::abs(n.y()),
                               std::sqrt(std::max(0.0, Pv(0, 0))) * std::abs(n.x())) +
                    (slipping_[j] ? 0.01 : 0.003);
  const double inst = std::hypot(0.01, std::min(1.0, sv / std::max(kSigmaSpeedFloorMps, speed)));
  const double decay = std::exp(-dt_g / kSigmaHoldS);
  gamma_sigma_[j] = gamma_sigma_init_ ? std::max(inst, decay * gamma_sigma_[j] + (1.0 - decay) * inst) : inst;
}

// Record the trace of the pods that lead (central, front), while the whole vehicle
// stands on one plane (docs/ESTIMATOR.md "The terrain trace"): then every wheel centre
// is at the same height over it, the chord from the rear to the front axle is
// parallel to it, and its elevation is the direction of the ground under the central
// and the front axle, from the attitude and the joint estimates alone (no integrated
// vertical velocity, whose start-up error the path directions carry). One plane: the
// end pods parallel (kink), the central axle on the chord, and (moving, not slipping)
// the three axles' path directions parallel, which does not depend on the common
// rotation.
inline void Estimator::RecordPlaneTrace(const AxleKinematics& axles) {
  const std::array<double, 3>& elev = axles.elev;
  const double dx = axles.x_m[1] - axles.x_m[2];
  const double dz = axles.z_m[1] - axles.z_m[2];
  const double chord = std::atan2(dz, dx);
  const double offset =
      (dx * (axles.z_m[0] - axles.z_m[2]) - dz * (axles.x_m[0] - axles.x_m[2])) / std::hypot(dx, dz);
  bool plane = std::abs(Wrap(elev[1] - elev[2])) < options_.trace_plane_kink_rad &&
               std::abs(offset) < options_.trace_plane_offset_m;
  double speed0 = 0.0;
  const Eigen::Vector2d t0 = AxleTangent(axles, 0, &speed0);
  for (std::size_t j = 0; j < 3 && plane; ++j) {
    double speed_j = 0.0;
    const Eigen::Vector2d tj = AxleTangent(axles, j, &speed_j);
    const double cross = t0.x() * tj.y() - t0.y() * tj.x();
    plane = !slipping_[j] && speed_j > options_.gamma_min_speed_mps &&
            std::abs(std::atan2(cross, t0.dot(tj))) < options_.trace_plane_path_rad;
  }
  if (plane) {
    RecordTrace(0, track_x_m_ + axles.x_m[0], chord);
    RecordTrace(1, track_x_m_ + axles.x_m[1], chord);
  }
}

const EstimatorOutput& Estimator::Update(const hw::SensorFrame& frame) {
  const double g = options_.geometry.gravity_mps2;
  double dt = frame.dt_s;
  if (!(dt > 0.0 && dt < 0.5)) dt = 0.0;
  Eigen::Vector3d u_B;
  const bool body_ok = frame.body_imu.valid && Finite(frame.body_imu) && UnitUp(frame.body_imu, g, &u_B);
  raw_body_ok_ = body_ok;
  body_gyro_ok_ = frame.body_imu.valid && Finite(frame.body_imu);
  if (body_gyro_ok_) w_B_ = frame.body_imu.gyro_radps;
  if (body_ok) {
    u_B_raw_ = u_B;
    raw_body_norm_ = frame.body_imu.accel_mps2.norm();
    w_B_ = frame.body_imu.gyro_radps;
    if (!body_tilt_init_) {
      g_B_ = u_B;
      body_tilt_init_ = true;
    } else {
      // Complementary filter: the world's "up" seen from B turns by -w_B. With the
      // motion model the accelerometer's gain falls off with the magnitude's departure
      // from g (an impact, a vertical acceleration), so that those samples barely tilt
      // the estimate; a horizontal acceleration leaves the magnitude near g and is
      // averaged out by the filter's time constant (0.25 s).
      double k = options_.body_tilt_gain;
      if (options_.tilt_motion_model) {
        const double dev = (raw_body_norm_ - g) / (0.05 * g);
        k /= 1.0 + dev * dev;
      }
      g_B_ -= dt * w_B_.cross(g_B_);
      g_B_ = ((1.0 - k) * g_B_.normalized() + k * u_B).normalized();
    }
  }
  for (int j = 1; j <= 2; ++j) UpdatePod(j, frame, dt, body_ok && body_tilt_init_, g_B_);
  if (options_.inertial_velocity && options_.tilt_motion_model) {
    UpdateGammaInertial(frame, dt);
  } else {
    UpdateGamma(frame, body_ok);
  }
  Publish(frame.stamp_s);
  return out_;
}

void Estimator::Publish(double stamp_s) {
  out_.stamp_s = stamp_s;
  out_.initialized = pods_[1].initialized && pods_[2].initialized;
  out_.body_pitch_rad = std::atan2(-g_B_.x(), std::hypot(g_B_.y(), g_B_.z()));
  out_.body_roll_rad = std::atan2(g_B_.y(), g_B_.z());
  for (int j = 1; j <= 2; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    const PodFilter& f = pods_[jj];
    PodEstimate& e = out_.pod(j);
    e.alpha_rad = f.x(0);
    e.beta_rad = f.x(1);
    e.alpha_rate_radps = f.x(2);
    e.beta_rate_radps = f.x(3);
    e.gamma_rad = gamma_[jj];
    Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(e.covariance.data()) = f.P;
    e.in_contact = true;  // the plant keeps end pods down; no force sensing to say otherwise
    e.imu_valid = imu_ok_[jj];
    model::EndPodAngles& c = out_.configuration.end_pod(j);
    c.alpha_rad = e.alpha_rad;
    c.beta_rad = e.beta_rad;
    c.gamma_rad = e.gamma_rad;
  }
  out_.gamma0_rad = gamma_[0];
  out_.central_in_contact = central_contact_;
  out_.v_O_H_mps = {v_O_H_.x(), v_O_H_.y()};
  out_.v_inertial_H_mps = {v_I_.x(), v_I_.y()};
  out_.slip_mps = slip_;
  out_.slipping = slipping_;
  out_.gamma_sigma_rad = gamma_sigma_;
  out_.trace_anchored = trace_anchored_;
  out_.configuration.gamma0_rad = gamma_[0];
}

}  // namespace rover::estimator
