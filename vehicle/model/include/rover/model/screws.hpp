#pragma once
// Limb twist systems and their reciprocal wrenches: the rows of B and D
// (docs/MODEL.md "Twist systems" and "Reciprocal screws, B and D", paper eqs. 5-9).
//
// Every twist and wrench here is referred to O and expressed in B. Rows of D are
// in the q_a order (wz1, vx1, wz0, vx0, wz2, vx2).
#include <array>
#include <cstdint>

#include "rover/common/status.hpp"
#include "rover/model/geometry.hpp"
#include "rover/model/spatial.hpp"

namespace rover::model {

/// Kinematic frames of one pod in B, for the current configuration.
struct PodFrames {
  RigidTransform X_BK;       ///< contact frame K_j (origin C_j) in B
  Eigen::Vector3d p_OC_B;    ///< axle midpoint C_j [m]
  Eigen::Vector3d p_OG_B;    ///< contact point G_j = C_j - R z_K [m]
  Eigen::Vector3d p_OJ_B;    ///< pivot J_j (zero for the central pod) [m]
  Eigen::Vector3d x_link_B;  ///< roll-joint axis x_link = Ry(alpha) x (end pods)
};

/// R_BP: the rotation of an end pod's frame P in B through its passive joints,
/// Ry(alpha) Rx(beta) (pitch joint, then roll joint).
[[nodiscard]] inline Eigen::Matrix3d PodRotation(const EndPodAngles& q) {
  return RotY(q.alpha_rad) * RotX(q.beta_rad);
}

/// X_BP: pod frame P_j in B. The central pod's (pod 0) is B itself, body-fixed at O;
/// an end pod's sits at its pivot J_j, turned by PodRotation. Pod 0, 1 or 2.
[[nodiscard]] RigidTransform PodFrameInBody(const Geometry& geometry, const Configuration& config, int pod);

/// Frames of pod j (0 central, 1 front, 2 rear). R_BP = PodRotation, R_PK = Ry(gamma).
[[nodiscard]] PodFrames ComputePodFrames(const Geometry& geometry, const Configuration& config, int pod);

/// Unit twists of one limb at O in B, in MODEL.md's order $1..$6:
/// $1 lateral slip, $2 pitch over the contact line, $3 yaw (wz, actuated),
/// $4 rolling (vx, actuated), $5 pitch joint, $6 roll joint. The central limb has
/// only $1..$4 (count = 4). Built from unit twists in K moved by Ad(X_BK).
struct LimbScrews {
  std::array<Twist, 6> screws;
  int count = 6;
};
[[nodiscard]] LimbScrews ComputeLimbScrews(const Geometry& geometry, const Configuration& config, int pod);

/// B (diagonal) and D of B q_a = D V_WB_B (MODEL.md eqs. 5-9).
/// Normalisation: an end-pod row W_ij is scaled to unit 6-norm when referred to the
/// pivot J_j, i.e. |m_J|^2 + |f|^2 = 1, which is MODEL.md's "unit couple" for W3 at
/// beta = 0 and "unit force" for W4; central rows are the paper's unit couple about
/// z_K0 and unit force along x_K0 through G0. Signs make B_ii >= 0.
struct ReciprocalSystem {
  std::array<Wrench, 6> rows;  ///< W_ij at O in B, q_a order
  Vector6 b_diag = Vector6::Zero();
  Matrix6 D = Matrix6::Zero();  ///< rows[i].coeffs() transposed, [m; f] columns
  /// Bit i set: the reciprocal space of row i was not one-dimensional (the limb's
  /// other screws are dependent, e.g. gamma_j = -90 deg); the row is a fallback.
  std::uint8_t degenerate_rows = 0;
};

/// Geometric construction (hot path, any pivot and axle location, any beta).
/// W3j = [a u; c z_K] at J_j with u = y_B x x_link, reciprocal to $1,$2,$4,$5,$6;
/// W4j = [a u; b1 x_K + b3 z_K] at J_j reciprocal to $1,$2,$3,$5,$6, the
/// coefficients being the cross product of the two remaining linear conditions.
/// With p_JC_P.y = 0 W4j is the pure force along G_j J_j (cos lambda_j = B).
[[nodiscard]] ReciprocalSystem ComputeReciprocalSystem(const Geometry& geometry, const Configuration& config);

/// Numeric construction for the end pods: null space of the 5x6 matrix of the limb's
/// other twists (fixed-size JacobiSVD), normalised as above. The central rows are the
/// paper's choice (its reciprocal space is three-dimensional). Slower; for checks.
[[nodiscard]] ReciprocalSystem ComputeReciprocalSystemNumeric(const Geometry& geometry,
                                                              const Configuration& config);

/// Index of q_a entries: row of (pod, actuated screw 3 or 4).
[[nodiscard]] constexpr int QaIndex(int pod, int screw) {
  ROVER_CHECK(pod >= 0 && pod < 3 && (screw == 3 || screw == 4), "QaIndex: pod 0..2, screw 3 or 4");
  const int base = pod == kFrontPod ? 0 : (pod == kCentralPod ? 2 : 4);
  return base + (screw == 3 ? 0 : 1);
}

}  // namespace rover::model
