// Inverse and forward velocity models, statics, traction ellipsoid and step-climb
// check (docs/MODEL.md). Fixed-size Eigen only: nothing here allocates.
// GCC 12 reports -Wmaybe-uninitialized inside Eigen's fixed-size JacobiSVD of odd sizes
// (a known false positive: the singular values are written before they are read).
// The state applies to the lines of the headers included here; our code below is
// still checked.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "rover/model/model.hpp"
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#include <algorithm>
#include <cmath>
#include <limits>
#include "rover/common/units.hpp"

namespace rover::model {
namespace {

// Rows of the singular B entries, and B^-1 with those entries set to zero.
std::uint8_t SafeInverseB(const Vector6& b_diag, double tol, Vector6* b_inv) {
  std::uint8_t singular = 0;
  for (int i = 0; i < 6; ++i) {
    const double b = b_diag(i);
    if (std::abs(b) < tol || !std::isfinite(b)) {
      (*b_inv)(i) = 0.0;
      singular = static_cast<std::uint8_t>(singular | (1U << static_cast<unsigned>(i)));
    } else {
      (*b_inv)(i) = 1.0 / b;
    }
  }
  return singular;
}

// Left singular values/vectors of a wide k x 6 block M, accurately: M^T = Q R
// (Householder), so M = R^T Q^T and M's singular values and left vectors are those of
// the square R^T. (An eigen-decomposition of M M^T would lose singular values below
// sqrt(eps) sigma_max; Eigen's rectangular JacobiSVD trips GCC 12's
// -Wmaybe-uninitialized, so the QR preconditioning is done here.)
template <int K>
void LeftSvd(const Eigen::Matrix<double, K, 6>& M, Eigen::Matrix<double, K, 1>* sv,
             Eigen::Matrix<double, K, K>* U) {
  const Eigen::HouseholderQR<Eigen::Matrix<double, 6, K>> qr(M.transpose());
  const Eigen::Matrix<double, K, K> R =
      qr.matrixQR().template topRows<K>().template triangularView<Eigen::Upper>();
  const Eigen::JacobiSVD<Eigen::Matrix<double, K, K>> svd(R.transpose(), Eigen::ComputeFullU);
  *sv = svd.singularValues();
  *U = svd.matrixU();
}

// Ellipsoid {M tau : |tau| <= scale}: semi-axes scale * sigma_k(M), axes M's left
// singular vectors.
Ellipsoid3 EllipsoidOf(const Eigen::Matrix<double, 3, 6>& M, double scale) {
  Ellipsoid3 e;
  LeftSvd<3>(M, &e.semi_axes, &e.axes);
  e.semi_axes *= scale;
  return e;
}

double Elevation(const Eigen::Vector3d& v_B) { return std::atan2(v_B.z(), v_B.x()); }

}  // namespace

Eigen::Matrix2d MonocycleJacobian(const Geometry& geometry) {
  const double R = geometry.wheel_radius_m;
  const double d = geometry.half_track_m;
  Eigen::Matrix2d ja;
  ja << R / d, -R / d, R, R;
  return 0.5 * ja;
}

Eigen::Matrix2d MonocycleJacobianInverse(const Geometry& geometry) {
  const double R = geometry.wheel_radius_m;
  const double d = geometry.half_track_m;
  Eigen::Matrix2d ja_inv;
  ja_inv << d / R, 1.0 / R, -d / R, 1.0 / R;
  return ja_inv;
}

Twist AlongCentralGround(const Configuration& config, const Twist& V_WB_B) {
  const double c = std::cos(config.gamma0_rad);
  const double s = std::sin(config.gamma0_rad);
  Twist out = V_WB_B;
  const double vx = V_WB_B.linear().x();
  const double vz = V_WB_B.linear().z();
  // Ry(g) = [c 0 s; 0 1 0; -s 0 c]
  out.linear().x() = c * vx + s * vz;
  out.linear().z() = -s * vx + c * vz;
  return out;
}

InverseResult InverseVelocity(const Geometry& geometry, const Configuration& config, const Twist& V_WB_B,
                              double wheel_rate_limit_radps, const ModelOptions& options) {
  return InverseVelocity(geometry, ComputeReciprocalSystem(geometry, config), V_WB_B, wheel_rate_limit_radps,
                         options);
}

InverseResult InverseVelocity(const Geometry& geometry, const ReciprocalSystem& rs, const Twist& V_WB_B,
                              double wheel_rate_limit_radps, const ModelOptions& options) {
  InverseResult out;
  if (!V_WB_B.coeffs().allFinite() || !rs.D.allFinite() || !rs.b_diag.allFinite()) {
    out.invalid_input = true;  // never let NaN reach the motors
    out.singular = true;
    out.d_condition = std::numeric_limits<double>::infinity();
    return out;
  }
  out.b_diag = rs.b_diag;
  out.b_min_abs = rs.b_diag.cwiseAbs().minCoeff();
  Vector6 b_inv;
  out.singular_rows = SafeInverseB(rs.b_diag, options.b_singular_tol, &b_inv);
  if (options.b_damping > 0.0) {
    const double lam = options.b_damping;
    for (int i = 0; i < 6; ++i) {
      const double b = rs.b_diag(i);
      if (std::isfinite(b) && std::abs(b) < 2.0 * lam) b_inv(i) = b / (0.75 * b * b + lam * lam);
    }
  }

  // Conditioning of D over the four nominally controllable rates (vx, vz, wy, wz):
  // sigma_1 / sigma_4. The singular values come from the eigenvalues of D^T D
  // (tridiagonal QR, cheaper than a 6x6 JacobiSVD on the hot path: docs/BENCHMARKS.md
  // "Kineto-static model"); squaring costs accuracy only below sqrt(eps) sigma_1
  // ~ 1.5e-8 sigma_1, far beneath the thresholds (max_d_condition 1e6, rank_rel_tol
  // 1e-6).
  Eigen::SelfAdjointEigenSolver<Matrix6> eig(rs.D.transpose() * rs.D, Eigen::EigenvaluesOnly);
  Vector6 sv;  // descending
  for (int k = 0; k < 6; ++k) sv(k) = std::sqrt(std::max(eig.eigenvalues()(5 - k), 0.0));
  out.d_rank = 0;
  for (int k = 0; k < 6; ++k) {
    if (sv(k) > options.rank_rel_tol * sv(0)) ++out.d_rank;
  }
  out.d_condition = sv(3) > 0.0 ? sv(0) / sv(3) : std::numeric_limits<double>::infinity();
  out.singular = out.singular_rows != 0 || !(out.d_condition <= options.max_d_condition);

  // q_a = B^-1 D V (rows with a singular B are zero, not divided through).
  out.qa = b_inv.cwiseProduct(rs.D * V_WB_B.coeffs());
  const Eigen::Matrix2d ja_inv = MonocycleJacobianInverse(geometry);
  for (int blk = 0; blk < 3; ++blk) {
    out.wheel_rates_radps.segment<2>(2 * blk) = ja_inv * out.qa.segment<2>(2 * blk);
  }

  // Saturation: one factor for all six wheels keeps the realised twist parallel to
  // the command (the map twist -> wheel rates is linear).
  const double peak = out.wheel_rates_radps.cwiseAbs().maxCoeff();
  if (std::isfinite(wheel_rate_limit_radps) && wheel_rate_limit_radps > 0.0 &&
      peak > wheel_rate_limit_radps) {
    out.saturation_scale = wheel_rate_limit_radps / peak;
    out.saturated = true;
    out.wheel_rates_radps *= out.saturation_scale;
    out.qa *= out.saturation_scale;
  }
  return out;
}

ForwardResult ForwardVelocity(const Geometry& geometry, const Configuration& config,
                              const WheelRates& wheel_rates_radps, const ModelOptions& options) {
  return ForwardVelocity(geometry, ComputeReciprocalSystem(geometry, config), wheel_rates_radps, options);
}

ForwardResult ForwardVelocity(const Geometry& geometry, const ReciprocalSystem& rs,
                              const WheelRates& wheel_rates_radps, const ModelOptions& options) {
  const Eigen::Matrix2d ja = MonocycleJacobian(geometry);
  Vector6 qa;
  for (int blk = 0; blk < 3; ++blk) {
    qa.segment<2>(2 * blk) = ja * wheel_rates_radps.segment<2>(2 * blk);
  }
  const Vector6 rhs = rs.b_diag.cwiseProduct(qa);  // B Ja theta_dot

  // Truncated SVD: least squares in the controllable subspace, minimum norm across it.
  const Eigen::JacobiSVD<Matrix6> svd(rs.D, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vector6& sv = svd.singularValues();
  const Vector6 ut_b = svd.matrixU().transpose() * rhs;
  Vector6 y = Vector6::Zero();
  ForwardResult out;
  for (int k = 0; k < 6; ++k) {
    if (sv(k) > options.rank_rel_tol * sv(0)) {
      y(k) = ut_b(k) / sv(k);
      ++out.rank;
    }
  }
  out.V_WB_B = Twist(Vector6(svd.matrixV() * y));
  out.residual = rhs - rs.D * out.V_WB_B.coeffs();
  out.residual_norm = out.residual.norm();
  return out;
}

double ContactDirectionIndex(double eps1_rad, double eps0_rad, double eps2_rad) {
  Eigen::Matrix<double, 2, 3> A;
  A << std::cos(eps1_rad), std::cos(eps0_rad), std::cos(eps2_rad), std::sin(eps1_rad), std::sin(eps0_rad),
      std::sin(eps2_rad);
  return std::sqrt(std::max((A * A.transpose()).determinant(), 0.0));
}

TractionResult Traction(const Geometry& geometry, const Configuration& config, double torque_limit_nm,
                        const ModelOptions& options) {
  return Traction(geometry, ComputeReciprocalSystem(geometry, config), config, torque_limit_nm, options);
}

TractionResult Traction(const Geometry& geometry, const ReciprocalSystem& rs, const Configuration& config,
                        double torque_limit_nm, const ModelOptions& options) {
  TractionResult out;
  Vector6 b_inv;
  out.singular_rows = SafeInverseB(rs.b_diag, options.b_singular_tol, &b_inv);
  out.singular = out.singular_rows != 0;

  // G = D^T B^-1 Ja^-T (power duality: tau . theta_dot = F_B . V_WB_B).
  const Eigen::Matrix2d ja_inv_t = MonocycleJacobianInverse(geometry).transpose();
  Matrix6 binv_jainvt = Matrix6::Zero();
  for (int blk = 0; blk < 3; ++blk) {
    binv_jainvt.block<2, 2>(2 * blk, 2 * blk) = b_inv.segment<2>(2 * blk).asDiagonal() * ja_inv_t;
  }
  out.G = rs.D.transpose() * binv_jainvt;

  const double scale = std::abs(torque_limit_nm);
  out.moment = EllipsoidOf(out.G.topRows<3>(), scale);
  out.force = EllipsoidOf(out.G.bottomRows<3>(), scale);

  // Sagittal force rows (fx, fz): the fx-fz ellipse and paper eq. 12,
  // sigma = sqrt(det(Gs Gs^T)) = product of Gs's singular values.
  Eigen::Matrix<double, 2, 6> Gs;
  Gs.row(0) = out.G.row(3);
  Gs.row(1) = out.G.row(5);
  Eigen::Vector2d sv2;
  Eigen::Matrix2d U2;
  LeftSvd<2>(Gs, &sv2, &U2);
  out.sigma = sv2(0) * sv2(1);
  out.sagittal.semi_axes = scale * sv2;
  const Eigen::Vector2d major = U2.col(0);
  double elev = std::atan2(major.y(), major.x());  // an axis: fold into (-pi/2, pi/2]
  if (elev > 0.5 * kPi) elev -= kPi;
  if (elev <= -0.5 * kPi) elev += kPi;
  out.sagittal.major_axis_elevation_rad = elev;

  const double eps1 = Elevation(ComputePodFrames(geometry, config, kFrontPod).X_BK.rotation().col(0));
  const double eps0 = Elevation(ComputePodFrames(geometry, config, kCentralPod).X_BK.rotation().col(0));
  const double eps2 = Elevation(ComputePodFrames(geometry, config, kRearPod).X_BK.rotation().col(0));
  out.sigma_c = ContactDirectionIndex(eps1, eps0, eps2);
  return out;
}

double FlatA0(const Geometry& geometry) { return geometry.wheel_radius_m - geometry.p_OC0_B.z(); }

double FlatTanLambda(const Geometry& geometry, int pod) {
  const EndPodGeometry& g = geometry.end_pod(pod);
  // Flat: R_BP = I, G = J + p_JC - R z, so G -> J is -p_JC + R z.
  const double dx = -g.p_JC_P.x();
  const double dz = -g.p_JC_P.z() + geometry.wheel_radius_m;
  return dz / dx;
}

WheelRates PlanarFlatWheelRates(const Geometry& geometry, double vx_mps, double vz_mps, double wy_radps,
                                double wz_radps) {
  // W4j is the unit force (c, 0, s)lambda_j through J_j; at O it adds a moment
  // (p_OJ x f).y = jz c - jx s, hence the wy term (zero for J = O, MODEL.md's case).
  const double R = geometry.wheel_radius_m;
  const double d = geometry.half_track_m;
  WheelRates w;
  const double rates[3][2] = {
      {wz_radps,
       vx_mps + FlatTanLambda(geometry, kFrontPod) * vz_mps +
           (geometry.front.p_OJ_B.z() - geometry.front.p_OJ_B.x() * FlatTanLambda(geometry, kFrontPod)) *
               wy_radps},
      {wz_radps, vx_mps - FlatA0(geometry) * wy_radps},
      {wz_radps,
       vx_mps + FlatTanLambda(geometry, kRearPod) * vz_mps +
           (geometry.rear.p_OJ_B.z() - geometry.rear.p_OJ_B.x() * FlatTanLambda(geometry, kRearPod)) *
               wy_radps}};
  for (int blk = 0; blk < 3; ++blk) {
    const double wz = rates[blk][0];
    const double vx = rates[blk][1];
    w(2 * blk) = (d * wz + vx) / R;
    w(2 * blk + 1) = (-d * wz + vx) / R;
  }
  return w;
}

ClimbLoads DefaultClimbLoads(const Geometry& geometry) {
  ClimbLoads loads;
  loads.front_pod_load_n = geometry.front.mass_kg * geometry.gravity_mps2;
  loads.pushing_normal_load_n = (geometry.central_mass_kg + geometry.rear.mass_kg) * geometry.gravity_mps2;
  return loads;
}

ClimbLoads PodClimbLoads(const Geometry& geometry, int pod) {
  ROVER_CHECK(pod >= 0 && pod < 3, "PodClimbLoads: pod 0..2");
  const double m[3] = {geometry.central_mass_kg, geometry.front.mass_kg, geometry.rear.mass_kg};
  ClimbLoads loads;
  loads.front_pod_load_n = m[pod] * geometry.gravity_mps2;
  loads.pushing_normal_load_n = (m[0] + m[1] + m[2] - m[pod]) * geometry.gravity_mps2;
  return loads;
}

ClimbCheck PodClimb(const Geometry& geometry, double axle_x_m, double axle_z_m, double riser_height_m,
                    const ClimbLoads& loads) {
  ClimbCheck out;
  const double R = geometry.wheel_radius_m;
  const double mu = geometry.friction_mu;
  out.lever_l_m = std::abs(axle_x_m);
  out.eq11_valid = riser_height_m >= R;
  // The contact: R ahead of the axle, at axle height on a face at least R high, else at
  // the edge, riser_height above the wheel's ground (the axle is R above that ground).
  const double x_c = axle_x_m + R;
  out.h_m = axle_z_m - R + std::min(riser_height_m, R);
  out.available_push_n = mu * loads.pushing_normal_load_n;
  // The friction on the face may act up or down: the push needed is least with it
  // turning the pod the way its load must be turned (s = sign(x_a)).
  const double s = axle_x_m >= 0.0 ? 1.0 : -1.0;
  const double denom = s * out.h_m + mu * std::abs(x_c);
  const bool finite = std::isfinite(riser_height_m) && std::isfinite(axle_x_m) && std::isfinite(axle_z_m);
  if (!finite || !(riser_height_m > 0.0) || !(denom > 0.0)) {
    out.required_push_n = std::numeric_limits<double>::infinity();
    out.margin = 0.0;
    out.climbable = false;
    return out;
  }
  out.required_push_n = loads.front_pod_load_n * out.lever_l_m / denom;
  out.margin = out.required_push_n > 0.0 ? out.available_push_n / out.required_push_n
                                         : std::numeric_limits<double>::infinity();
  out.climbable = out.margin >= 1.0;
  return out;
}

ClimbCheck StepClimb(const Geometry& geometry, double step_height_m, const ClimbLoads& loads) {
  // The front pod on flat ground: its axle L ahead of the pivot and R above the ground,
  // the pivot a0 + its offset above the ground (O is a0 above G0).
  const double pivot_height_m = FlatA0(geometry) + geometry.front.p_OJ_B.z();
  return PodClimb(geometry, std::abs(geometry.front.p_JC_P.x()), geometry.wheel_radius_m - pivot_height_m,
                  step_height_m, loads);
}

}  // namespace rover::model
