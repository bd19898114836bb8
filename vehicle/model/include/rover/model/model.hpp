#pragma once
// The kineto-static model of the articulated six-wheel rover (docs/MODEL.md, paper
// "Kineto-static analysis of an articulated six-wheel rover"). Pure Eigen, no heap
// allocation: every per-cycle call below works on fixed-size matrices only.
//
// Per-cycle API used by the vehicle's control loop and estimator:
//   InverseResult  InverseVelocity(geometry, config, V_WB_B, wheel_rate_limit_radps)
//   ForwardResult  ForwardVelocity(geometry, config, wheel_rates_radps)
//   TractionResult Traction(geometry, config, torque_limit_nm)
//   ClimbCheck     StepClimb(geometry, step_height_m, loads)
#include <cstdint>

#include "rover/model/geometry.hpp"
#include "rover/model/screws.hpp"
#include "rover/model/spatial.hpp"

namespace rover::model {

/// Thresholds of the singularity handling (defaults used by the overloads without it).
struct ModelOptions {
  /// |B_ii| below this is singular: that q_a row is zeroed and flagged, never divided.
  double b_singular_tol = 1e-2;
  /// Damped inverse of B in the inverse model (docs/CONTROL.md "Wheel commands"):
  /// lambda > 0 replaces 1/b by b / (0.75 b^2 + lambda^2) for |b| < 2 lambda (equal at
  /// |b| = 2 lambda, 0 at b = 0, at most 0.58 / lambda), so the rates stay bounded and
  /// continuous through a singular configuration instead of jumping to the limit or to
  /// zero. 0 (default): the raw inverse with singular rows zeroed.
  double b_damping = 0.0;
  /// A singular value of D below rank_rel_tol * sigma_max(D) is outside the
  /// controllable subspace (forward model, rank, conditioning).
  double rank_rel_tol = 1e-6;
  /// Conditioning of D over its four nominally controllable directions above this
  /// also flags the configuration singular.
  double max_d_condition = 1e6;
};

/// Monocycle Jacobian Ja (paper eq. 1): [wz; vx] = Ja [theta_dot_1; theta_dot_2].
[[nodiscard]] Eigen::Matrix2d MonocycleJacobian(const Geometry& geometry);
/// Ja^-1 = [d/R 1/R; -d/R 1/R].
[[nodiscard]] Eigen::Matrix2d MonocycleJacobianInverse(const Geometry& geometry);

/// Result of the inverse velocity model. Wheel rates are after saturation; qa is the
/// matching (scaled) actuated rate vector (wz1, vx1, wz0, vx0, wz2, vx2).
struct InverseResult {
  WheelRates wheel_rates_radps = WheelRates::Zero();
  Vector6 qa = Vector6::Zero();      ///< [rad/s, m/s] alternating
  Vector6 b_diag = Vector6::Zero();  ///< B's diagonal
  double saturation_scale = 1.0;     ///< in (0, 1]: factor applied to all six rates
  bool saturated = false;
  bool singular = false;           ///< some |B_ii| < tol or D ill-conditioned
  std::uint8_t singular_rows = 0;  ///< bit i: q_a row i zeroed (|B_ii| < tol)
  double b_min_abs = 0.0;          ///< min_i |B_ii|
  double d_condition = 0.0;        ///< sigma_1 / sigma_4 of D (4 controllable rates)
  int d_rank = 0;                  ///< numerical rank of D
  /// The twist or the configuration had a NaN/Inf: all outputs are zero.
  bool invalid_input = false;
};

/// Inverse velocity model (MODEL.md "Inverse velocity model", paper eq. 9):
/// q_a = B^-1 D V_WB_B, theta_dot_j = Ja^-1 [wz_j; vx_j], then the saturation rule:
/// if max |theta_dot| > limit, all six rates are multiplied by limit / max, which
/// realises the commanded twist scaled by that factor (direction preserved).
/// Rows with |B_ii| < tol are set to zero and flagged instead of divided through.
/// A non-positive or non-finite limit disables saturation. A non-finite twist or
/// configuration gives zero wheel rates with invalid_input and singular set.
[[nodiscard]] InverseResult InverseVelocity(const Geometry& geometry, const Configuration& config,
                                            const Twist& V_WB_B, double wheel_rate_limit_radps,
                                            const ModelOptions& options = ModelOptions{});
/// Same, reusing an already computed reciprocal system (the estimator and the control
/// loop share one per cycle).
[[nodiscard]] InverseResult InverseVelocity(const Geometry& geometry, const ReciprocalSystem& rs,
                                            const Twist& V_WB_B, double wheel_rate_limit_radps,
                                            const ModelOptions& options = ModelOptions{});

/// The operator's twist with its sagittal velocity laid onto the central pod's ground:
/// v' = Ry(gamma0) v, so "forward" is along the central traction direction x_K0 and a
/// commanded vertical rate along the contact normal z_K0; angular rates and lateral
/// velocity unchanged (MODEL.md: R_PK = Ry(gamma), C_0 above O). A body-frame forward
/// velocity is only admissible while the central ground is parallel to the body
/// (gamma0 = 0): on a slope under a level body it pushes the central wheels into the
/// ground, and the inverse model's rates then disagree with what the mechanism can do
/// (the slip either way: docs/BENCHMARKS.md "Alternatives measured against the
/// defaults"). The vehicle applies this before InverseVelocity; the model itself stays
/// the paper's q_a = B^-1 D V.
[[nodiscard]] Twist AlongCentralGround(const Configuration& config, const Twist& V_WB_B);

/// Result of the forward model (odometry and slip).
struct ForwardResult {
  Twist V_WB_B;                        ///< least-squares twist in the controllable subspace
  Vector6 residual = Vector6::Zero();  ///< B Ja theta_dot - D V (slip; zero without slip)
  double residual_norm = 0.0;
  int rank = 0;  ///< dimension of the controllable subspace used
};

/// Forward model (MODEL.md "Forward model"): solves B Ja theta_dot = D V in least
/// squares over the controllable subspace (D's singular directions above
/// rank_rel_tol), minimum norm in the uncontrollable ones (lateral rate, roll rate).
[[nodiscard]] ForwardResult ForwardVelocity(const Geometry& geometry, const Configuration& config,
                                            const WheelRates& wheel_rates_radps,
                                            const ModelOptions& options = ModelOptions{});
/// The forward model's options for MEASURED wheel rates (encoder noise, a configuration
/// from an estimate): a direction of D weaker than 1 % of the strongest counts as
/// uncontrollable, so that the lateral and roll rates of nearly level ground, whose
/// singular values an estimate's small errors lift just above zero, cannot turn the
/// encoders' noise into metres per second.
[[nodiscard]] inline ModelOptions MeasuredRatesOptions() {
  ModelOptions o;
  o.rank_rel_tol = 1e-2;
  return o;
}
[[nodiscard]] ForwardResult ForwardVelocity(const Geometry& geometry, const ReciprocalSystem& rs,
                                            const WheelRates& wheel_rates_radps,
                                            const ModelOptions& options = ModelOptions{});

/// An ellipsoid {G_x tau : |tau| <= tau_max} of a 3-row block of G.
struct Ellipsoid3 {
  Eigen::Vector3d semi_axes = Eigen::Vector3d::Zero();  ///< descending [N or N m]
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();   ///< column k: unit axis of semi_axes(k)
};
/// The sagittal (fx, fz) force ellipse.
struct SagittalEllipse {
  Eigen::Vector2d semi_axes = Eigen::Vector2d::Zero();  ///< (major, minor) [N]
  double major_axis_elevation_rad = 0.0;  ///< elevation of the major axis from +x toward +z, (-pi/2, pi/2]
};

/// Statics and traction (MODEL.md "Statics and the traction ellipsoid", paper §3).
struct TractionResult {
  Matrix6 G = Matrix6::Zero();  ///< F_B = G tau, G = D^T B^-1 Ja^-T (singular rows' B^-1 -> 0)
  Ellipsoid3 force;             ///< rows fx, fy, fz of G, scaled by the torque limit
  Ellipsoid3 moment;            ///< rows mx, my, mz of G, scaled by the torque limit
  SagittalEllipse sagittal;     ///< rows fx, fz of G, scaled by the torque limit
  double sigma = 0.0;           ///< paper eq. 12 for |tau| <= 1: sqrt(det(Gf Gf^T)) [1/m^2]
  double sigma_c = 0.0;         ///< contact-direction index sqrt(det(A A^T)), A = [t1 t0 t2]
  bool singular = false;        ///< some |B_ii| < tol (those columns of G are zero)
  std::uint8_t singular_rows = 0;
};

[[nodiscard]] TractionResult Traction(const Geometry& geometry, const Configuration& config,
                                      double torque_limit_nm, const ModelOptions& options = ModelOptions{});
[[nodiscard]] TractionResult Traction(const Geometry& geometry, const ReciprocalSystem& rs,
                                      const Configuration& config, double torque_limit_nm,
                                      const ModelOptions& options = ModelOptions{});

/// Contact-direction index (MODEL.md): sigma_c = sqrt(det(A A^T)), A = [t1 t0 t2],
/// t_j = (cos eps_j, sin eps_j), eps_j the elevation of x_Kj in B.
[[nodiscard]] double ContactDirectionIndex(double eps1_rad, double eps0_rad, double eps2_rad);

/// Loads of the step-climb check [N].
struct ClimbLoads {
  double front_pod_load_n = 0.0;       ///< P: weight carried by the front pod
  double pushing_normal_load_n = 0.0;  ///< normal load on the wheels that push (central + rear)
};
/// Loads from the geometry's masses and g (each pod carries its own weight).
[[nodiscard]] ClimbLoads DefaultClimbLoads(const Geometry& geometry);

/// Paper eq. 11 (MODEL.md "Step climbing"): (L + R) ft + h fn = P L with ft <= mu fn
/// gives the push needed fn >= P L / (mu (L + R) + h); the other pods can push with
/// at most mu times their normal load. h is the contact's height above the pivot: the
/// wheel touches the face at axle height R if the step is at least R high, otherwise
/// at the edge (step height), where eq. 11 is only an approximation (valid = false).
struct ClimbCheck {
  double required_push_n = 0.0;   ///< fn
  double available_push_n = 0.0;  ///< mu * pushing normal load
  double margin = 0.0;            ///< available / required (climbable if >= 1)
  double h_m = 0.0;               ///< contact height above the pivot
  double lever_l_m = 0.0;         ///< L: horizontal pivot-to-axle distance of the front pod
  bool climbable = false;
  bool eq11_valid = false;  ///< step_height >= R (contact on the vertical face)
};
[[nodiscard]] ClimbCheck StepClimb(const Geometry& geometry, double step_height_m, const ClimbLoads& loads);

/// Loads of pod j (kCentralPod, kFrontPod, kRearPod) meeting a riser: its own weight,
/// and the other two pods' normal loads pushing (each pod carries its own weight).
[[nodiscard]] ClimbLoads PodClimbLoads(const Geometry& geometry, int pod);

/// Eq. 11 for any pod in any sagittal pose (docs/MODEL.md "Step climbing"): the pod's
/// axle at (axle_x_m, axle_z_m) from the point its load turns about (its pivot J_j; for
/// the central pod, rigid with the body, the end pods' pivots), x along the travel, z
/// up, and a riser of riser_height_m ahead of its wheels. The face touches the wheel R
/// ahead of the axle, at axle height (riser >= R) or at the edge (riser < R, the
/// approximation StepClimb makes). Moments about the pivot, fn z_c + ft x_c = P x_a with
/// |ft| <= mu fn, give fn >= P |x_a| / (s z_c + mu |x_c|), s = sign(x_a): the paper's
/// front pod for a pivot behind the axle, a rear pod for one ahead of it. An axle above
/// its pivot (x_a = 0) needs no push: the margin is infinite. lever_l_m is |x_a|, h_m z_c.
[[nodiscard]] ClimbCheck PodClimb(const Geometry& geometry, double axle_x_m, double axle_z_m,
                                  double riser_height_m, const ClimbLoads& loads);

/// Planar flat-ground closed form (paper eq. 10 and control model, MODEL.md check 1):
/// alpha = beta = gamma = 0; wz_j = wz, vx1 = vx + tan(lambda1) vz, vx0 = vx - a0 wy,
/// vx2 = vx + tan(lambda2) vz, then Ja^-1. No saturation. For the benchmark and as
/// the reference of the general model.
[[nodiscard]] WheelRates PlanarFlatWheelRates(const Geometry& geometry, double vx_mps, double vz_mps,
                                              double wy_radps, double wz_radps);
/// tan(lambda_j) of the flat configuration: elevation of the line G_j -> J_j.
[[nodiscard]] double FlatTanLambda(const Geometry& geometry, int pod);
/// a0: height of O above G0 on flat ground [m].
[[nodiscard]] double FlatA0(const Geometry& geometry);

}  // namespace rover::model
