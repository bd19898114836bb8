// The joint filters of the end pods (docs/ESTIMATOR.md "Joint angles"): per pod a
// 4-state Kalman filter [alpha, beta, alpha_rate, beta_rate] on the gyro rates, the
// accelerometer tilt and the optional joint encoders.
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include "estimator_internal.hpp"
#include "rover/model/screws.hpp"

namespace rover::estimator {
namespace {

// The derivatives of Rx and Ry by their angle, for the tilt measurement's Jacobian.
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

}  // namespace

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
  if (!Usable(imu) || !UnitUp(imu, options_.geometry.gravity_mps2, &u_P)) return;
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
  const bool pod_ok = Usable(imu) && UnitUp(imu, g, &u_P);
  imu_ok_[jj] = pod_ok;
  // A gyro sample is good whatever its accelerometer reads: at an impact (a wheel
  // meeting a riser) the specific force fails the tilt plausibility test while the pod
  // turns fastest.
  const bool pod_gyro_ok = Usable(imu);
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

// The steps of UpdatePod are defined inline: they serve one update path, which the
// compiler can then keep as one body.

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
  // IMUs sampled apart (ImuAligner interpolated them to one instant) can disagree by up
  // to that fraction of a frame's change of the specific force: the pulses a stepped
  // wheel command gives while the rover speeds up, which a line between two frames'
  // means does not follow.
  const double align =
      imu_age_fraction_ * std::max(f_change_mps2_[0], f_change_mps2_[static_cast<std::size_t>(j)]);
  const double rel = (w_dot * p_JC.norm() + std::abs(f_P.norm() - raw_body_norm_) + align) / g;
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

}  // namespace rover::estimator
