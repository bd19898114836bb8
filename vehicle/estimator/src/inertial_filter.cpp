// The inertial velocity of O and the path directions it gives (docs/ESTIMATOR.md
// "Inertial velocity"): a strap-down velocity fused with the wheel speeds of the pods
// that do not slip, held by the zero-velocity update, the level anchor and the
// terrain-trace anchor; per pod its path direction, gamma and gamma sigma; the
// recording of the terrain trace.
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include "estimator_internal.hpp"

namespace rover::estimator {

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
// An end axle's velocity v_O + a_j may change within a frame by this much more than its
// pod's own accelerometer says before the change is not believed [m/s]: 6 m/s^2 over a
// 5 ms frame, far beyond what attitude and accelerometer errors make of it.
constexpr double kUnfeltVelocityStepMps = 0.03;
// ... for at most this many frames in a row (then v_O + a_j is taken as it is).
constexpr int kUnfeltMaxFrames = 2;
// The inertial filter's variances at its start (and at a restart): velocity [m^2/s^2]
// and accelerometer bias [m^2/s^4].
constexpr double kStartVelocityVar = 0.05 * 0.05;
constexpr double kStartBiasVar = 0.03 * 0.03;
}  // namespace

// The inertial design (docs/ESTIMATOR.md "Inertial velocity"): the axle midpoint Cj stays
// on its wheel-centre path whatever the wheels slip, so v_Cj = v_O + a_j is along the
// path's tangent; with v_O from the IMU (fused with the wheel speeds of the pods that
// do not slip), every moving pod's path direction is the direction of v_O + a_j.
void Estimator::UpdateGammaInertial(const hw::SensorFrame& frame, double dt) {
  const hw::ImuSample& imu = frame.body_imu;
  inertial_gap_ = inertial_gap_ || !frame.continuous;
  std::array<double, 3> s{};
  // A frame without the velocity update also leaves a gap in the trace's along-track
  // coordinate (the rover moves on): the trace is forgotten rather than misregistered.
  if (!Usable(imu) || !frame.wheels.valid || !pods_[1].initialized || !pods_[2].initialized ||
      !body_tilt_init_ || !PodWheelSpeeds(frame.wheels, options_.geometry.wheel_radius_m, &s)) {
    ResetTrace();
    ForgetAxleVelocities();
    return;
  }
  const Eigen::Vector3d& w_B = imu.gyro_radps;
  const bool after_gap = inertial_init_ && inertial_gap_;
  inertial_gap_ = false;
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
  if (after_gap) {
    // Over a gap the IMUs were not integrated across (a stalled driver), the rover may
    // have stopped or started: the velocity is the wheels' again. Kept, its jump would be
    // the next update's innovation, which the velocity-bias correlation puts into the
    // bias, and the velocity would then run off (docs/ESTIMATOR.md "Losing the inertial
    // velocity").
    RestartInertialVelocity(axles, s, true);
  } else if (dt > 0.0) {
    PredictInertial(imu, R_HB, dt);
  }
  const double v_min = options_.gamma_min_speed_mps;
  const bool at_rest =
      std::max({std::abs(s[0]), std::abs(s[1]), std::abs(s[2])}) < 0.5 * v_min && w_B.norm() < 0.02;
  ClearTraceAnchors();
  if (at_rest) {
    ZeroVelocityUpdate();
    trace_.CountRest(dt);
    inertial_lost_s_ = 0.0;
  } else {
    trace_.EndRest();
    FuseWheelSpeeds(axles, s);
    ApplyLevelAnchor(axles);
    if (options_.terrain_trace) ApplyTraceAnchor(axles);
    GuardInertialVelocity(axles, s, dt);
  }
  if (dt > 0.0) CorrectInertialAttitude(imu, v_prev, dt);
  central_contact_ = !slipping_[0];
  v_O_H_ = xi_.head<2>();
  v_I_ = xi_.head<2>();
  v_init_ = true;
  const double dt_g = dt > 0.0 ? dt : 0.005;
  const Eigen::Matrix2d Pv = Pi_.block<2, 2>(0, 0);
  NotePodAccelerations(frame, axles);
  for (std::size_t j = 0; j < 3; ++j) UpdateInertialGamma(j, axles, Pv, dt_g);
  gamma_sigma_init_ = true;
  if (options_.terrain_trace && !at_rest && xi_(0) > 0.5 * v_min) RecordPlaneTrace(axles);
}

// The steps of UpdateGammaInertial are defined inline: they serve one update path,
// which the compiler can then keep as one body.

// The attitude from the complementary filter's first samples (at rest: exact up to the
// accelerometer bias); the velocity from the wheels (zero from rest).
inline void Estimator::InitInertial(const std::array<double, 3>& s) {
  g_I_ = g_B_;
  xi_.setZero();
  xi_(0) = 0.5 * (s[1] + s[2]);
  // At rest the level frame is the specific force's direction, so the accelerometer's
  // offset along it is all of the vertical bias there is: the reading's magnitude
  // against g (docs/SENSORS.md "What is observable at rest"). Left at zero it would
  // drift the vertical velocity by the offset (20 mg out of the box: 0.2 m/s per s).
  xi_(3) = raw_body_norm_ - options_.geometry.gravity_mps2;
  StartInertialCovariance();
  inertial_init_ = true;
}

// The start's uncertainty, uncorrelated (kStartVelocityVar, kStartBiasVar).
inline void Estimator::StartInertialCovariance() {
  Pi_.setZero();
  Pi_(0, 0) = Pi_(1, 1) = kStartVelocityVar;
  Pi_(2, 2) = Pi_(3, 3) = kStartBiasVar;
  acc_lp_.setZero();
  common_var_m2ps2_ = Pi_(1, 1);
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
  trace_.Advance(dt, xi_(0), (R_HB * imu.gyro_radps).z());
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
  return ForwardTangent(xi_.head<2>() + axles.a[j], j, speed);
}

inline Eigen::Vector2d Estimator::ForwardTangent(const Eigen::Vector2d& v_C, std::size_t j,
                                                 double* speed) const {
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
//    pod's ground is usually the central pod's: full weight there. Below that, a
//    pod far more parallel to the central pod than to the other end pod shares the
//    central pod's plane, and the other is on another (a plank's ramp or a ramp's
//    foot, met straight or at a slant): the pod is weighed by its own kink against
//    the central pod, `inertial_anchor_central_kink_scale` times, where that is the
//    smaller. On ground uneven everywhere (rough ground) a pod is parallel to the
//    body only by chance and seldom by that margin, so the end pods' kink weighs it;
//  * (below that kink) the pod's path direction against the central pod's: on one
//    plane all axles move in parallel. The angle between the two directions does not
//    depend on the common rotation the anchor is there to fix (both turn with it).
inline void Estimator::ApplyLevelAnchor(const AxleKinematics& axles) {
  const std::array<Eigen::Vector2d, 3>& a = axles.a;
  const std::array<double, 3>& elev = axles.elev;
  const double v_min = options_.gamma_min_speed_mps;
  const double kink = std::abs(Wrap(elev[1] - elev[2]));
  const bool kinked = kink >= options_.inertial_anchor_kink_max_rad;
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
    const double kink_j =
        std::min(kink, options_.inertial_anchor_central_kink_scale * std::abs(Wrap(elev[j] - elev[0])));
    const double kr = kinked ? 0.0 : kink_j / options_.inertial_anchor_kink_rad;
    const double ra =
        options_.inertial_anchor_sigma_mps * options_.inertial_anchor_sigma_mps * (1.0 + kr * kr);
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
    const double x_j_m = axles.x_m[j];  // axle j from O, forward [m]
    double eps_t = 0.0;
    // The front pod's trace first; the rear pod also follows the central pod's.
    if (!trace_.Direction(1, x_j_m, &eps_t) && !(j == 2 && trace_.Direction(0, x_j_m, &eps_t))) continue;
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

// Two states the filter cannot leave by itself once a velocity error is larger than the
// prediction's sigma (one accelerometer sample far off, an impact integrated wrong):
//  * every pod slips against the prediction, so no wheel speed corrects it;
//  * the velocity turned toward the vertical with the wheels' speed: a wheel speed
//    measures the axle's speed along its own path, which any direction satisfies, and
//    the level anchor leaves out a pod whose path is far from its x axis (a pod on a
//    face), so nothing turns it back. Every pod's path far from its x axis at once is
//    no ground the rover meets: one pod on a face, the other two roll on.
// Lasting inertial_lost_after_s while the wheels turn, either is taken as the velocity
// lost. A rover blocked with every wheel spinning looks the same as the first, and is
// then taken as moving at its wheels' speed, as wheel odometry takes it.
inline void Estimator::GuardInertialVelocity(const AxleKinematics& axles, const std::array<double, 3>& s,
                                             double dt) {
  const double wheels = std::max({std::abs(s[0]), std::abs(s[1]), std::abs(s[2])});
  bool all_slip = true;
  bool all_off_axis = true;
  for (std::size_t j = 0; j < 3; ++j) {
    all_slip = all_slip && slipping_[j];
    all_off_axis = all_off_axis && std::abs(gamma_[j]) > options_.inertial_lost_gamma_rad;
  }
  const bool lost = wheels > options_.gamma_min_speed_mps && (all_slip || all_off_axis);
  inertial_lost_s_ = lost ? inertial_lost_s_ + dt : 0.0;
  if (inertial_lost_s_ < options_.inertial_lost_after_s) return;
  RestartInertialVelocity(axles, s, false);
  inertial_lost_s_ = 0.0;
  ++out_.inertial_restarts;
}

// Each axle at its wheels' speed along its path: v_O + a_j = s_j x_j, averaged over the
// pods; the velocity's and the bias's variances as at the start, so that the wheels and
// the anchors set them again. With `paths_known` (after a gap: the paths were not in
// doubt) x_j is the path's last estimated direction and the paths and the trace are
// kept; otherwise (a lost velocity, which the paths came from) x_j is the pod's x axis
// in the sagittal plane of H, which becomes the path, and the trace is forgotten.
inline void Estimator::RestartInertialVelocity(const AxleKinematics& axles, const std::array<double, 3>& s,
                                               bool paths_known) {
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
  for (std::size_t j = 0; j < 3; ++j) {
    if (!paths_known) eps_[j] = axles.elev[j];
    const Eigen::Vector2d x_j{std::cos(eps_[j]), std::sin(eps_[j])};
    v += (s[j] * x_j - axles.a[j]) / 3.0;
  }
  xi_.head<2>() = v;
  // The trace's along-track coordinate came from the lost velocity: it is forgotten
  // rather than misregistered. (After a gap it is off by what the rover rolled unseen,
  // at most a braking distance.)
  if (!paths_known) ResetTrace();
  const Vec4 var = Pi_.diagonal();
  StartInertialCovariance();
  Pi_(2, 2) = std::max(var(2), kStartBiasVar);
  Pi_(3, 3) = std::max(var(3), kStartBiasVar);
  ForgetAxleVelocities();
  slipping_ = {false, false, false};
}

// The accelerometer corrects the inertial attitude only slowly, and only while the
// specific force is g and the fused velocity steady (no motion acceleration to take
// for a tilt); the bias states absorb the rest (g times the tilt error).
inline void Estimator::CorrectInertialAttitude(const hw::ImuSample& imu, const Eigen::Vector2d& v_prev,
                                               double dt) {
  const double g = options_.geometry.gravity_mps2;
  const Eigen::Vector2d acc = (xi_.head<2>() - v_prev) / dt;
  acc_lp_ += std::min(1.0, dt / 0.2) * (acc - acc_lp_);
  // A turn at steady speed is no acceleration along the path: its yaw rate (about up)
  // does not shut the correction out, and its centripetal part w x v is taken out of
  // the specific force (B at O; v_B from the fused sagittal velocity).
  const Eigen::Vector3d& w_B = imu.gyro_radps;
  const Eigen::Vector3d w_tilt_B = w_B - w_B.dot(g_I_) * g_I_;
  const Eigen::Vector3d v_B = LevelHeadingRotation(g_I_).transpose() * Eigen::Vector3d(xi_(0), 0.0, xi_(1));
  const Eigen::Vector3d f_B = imu.accel_mps2 - w_B.cross(v_B);
  const double fn = f_B.norm();
  if (std::abs(fn - g) < 0.02 * g && acc_lp_.norm() < 0.05 && w_tilt_B.norm() < 0.05) {
    const double k = std::min(1.0, dt / options_.inertial_tilt_time_constant_s);
    g_I_ = ((1.0 - k) * g_I_ + k * f_B / fn).normalized();
  }
}

inline void Estimator::NotePodAccelerations(const hw::SensorFrame& frame, const AxleKinematics& axles) {
  for (int j = 1; j <= 2; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    // Whatever its tilt test says: at an impact the specific force is far from g.
    const hw::ImuSample& imu = frame.pod_imu(j);
    a_C_ok_[jj] = Usable(imu);
    if (!a_C_ok_[jj]) continue;
    const Eigen::Vector3d f_H = axles.R_HP[jj] * imu.accel_mps2;
    a_C_H_mps2_[jj] = {f_H.x(), f_H.z() - options_.geometry.gravity_mps2};
  }
}

// IMUs sampled apart: over a frame in which another pod's velocity changes at once (the
// central pod landing behind an end pod), the aligner's line between two samples of each
// IMU cannot follow the step, and the gyros' relative rate in a_j can be off by a large
// share of it for a frame: the end axle's v_O + a_j then swings by tens of degrees while
// the pod rolls on. Its own accelerometer, at Cj, says how much its velocity really
// changed; a change it did not feel is not believed for up to kUnfeltMaxFrames frames.
inline Eigen::Vector2d Estimator::FeltAxleVelocity(std::size_t j, const Eigen::Vector2d& v_C, double dt) {
  Eigen::Vector2d v = v_C;
  if (j != 0 && a_C_ok_[j] && v_C_prev_ok_[j] && dt > 0.0) {
    const Eigen::Vector2d felt = v_C_prev_H_mps_[j] + dt * a_C_H_mps2_[j];
    if ((v_C - felt).norm() > kUnfeltVelocityStepMps && v_C_unfelt_[j] < kUnfeltMaxFrames) {
      v = felt;
      ++v_C_unfelt_[j];
    } else {
      v_C_unfelt_[j] = 0;
    }
  }
  v_C_prev_H_mps_[j] = v;
  v_C_prev_ok_[j] = true;
  return v;
}

inline void Estimator::UpdateInertialGamma(std::size_t j, const AxleKinematics& axles,
                                           const Eigen::Matrix2d& Pv, double dt_g) {
  double speed = 0.0;
  const Eigen::Vector2d v_C = xi_.head<2>() + axles.a[j];
  const Eigen::Vector2d t = ForwardTangent(FeltAxleVelocity(j, v_C, dt_g), j, &speed);
  const Eigen::Vector2d n{-t.y(), t.x()};
  const double sig_n = std::sqrt(std::max(0.0, n.dot(Pv * n)));
  // A pod moving faster than its velocity's uncertainty, its velocity not a small
  // difference of large ones: its path direction is the direction of its axle's
  // velocity; otherwise (the rover standing, all wheels spinning, an end pod all but
  // standing while the body pivots about it as the central pod falls from a drop) the
  // direction is ill-defined and held. There the IMUs' errors (gyro scale and
  // misalignment, the accelerometers' through the fall and the impact) turn the small
  // sum far off. The landing's frame is still ill-conditioned but above the entry, hence
  // the higher exit; a higher entry would also hold the rear pod while it rolls over the
  // drop's edge, where its path really turns (docs/BENCHMARKS.md "IMUs out of the box").
  const double parts_mps = xi_.head<2>().norm() + axles.a[j].norm();
  const double share = parts_mps > 0.0 ? v_C.norm() / parts_mps : 1.0;
  eps_ill_conditioned_[j] = share < (eps_ill_conditioned_[j] ? options_.gamma_ill_conditioned_exit_share
                                                             : options_.gamma_ill_conditioned_enter_share);
  if (!eps_ill_conditioned_[j] && speed > std::max(options_.gamma_min_speed_mps, 3.0 * sig_n)) {
    eps_[j] = std::atan2(t.y(), t.x());
  }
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
    trace_.Record(0, axles.x_m[0], chord, axles.cross_slope[0]);
    trace_.Record(1, axles.x_m[1], chord, axles.cross_slope[1]);
  }
}

void Estimator::ForgetAxleVelocities() {
  v_C_prev_ok_ = {false, false, false};
  eps_ill_conditioned_ = {false, false, false};
}

void Estimator::ResetTrace() {
  trace_.Reset();
  ClearTraceAnchors();
}

inline void Estimator::ClearTraceAnchors() {
  trace_anchored_ = {false, false, false};
  trace_found_ = {false, false, false};
}

}  // namespace rover::estimator
