#pragma once
// Mechanism geometry and configuration of the articulated six-wheel rover
// (docs/MODEL.md "Mechanism"). Pure data: shared by the kineto-static model, the
// simulator (which must NOT reuse the reciprocal-screw model, only this data) and
// the estimator.
//
// Indexing used everywhere in the project:
//   pods   j = 0 central, 1 front, 2 rear
//   wheels [front right, front left, central right, central left, rear right, rear left]
//   q_a    (wz1, vx1, wz0, vx0, wz2, vx2)
#include <Eigen/Core>

#include <array>
#include <cstddef>

#include "rover/common/status.hpp"

namespace rover::model {

inline constexpr std::size_t kNumWheels = 6;
inline constexpr int kCentralPod = 0;
inline constexpr int kFrontPod = 1;
inline constexpr int kRearPod = 2;

/// Geometry of one end pod (j = 1 front, 2 rear).
struct EndPodGeometry {
  /// J_j: pivot of the passive pitch/roll joints, from O, expressed in B [m].
  Eigen::Vector3d p_OJ_B = Eigen::Vector3d::Zero();
  /// C_j: axle midpoint, from J_j, expressed in P_j (fixed in the pod) [m].
  Eigen::Vector3d p_JC_P = Eigen::Vector3d::Zero();
  double mass_kg = 50.0;
};

/// Whole-vehicle geometry; the defaults are MODEL.md's default geometry
/// (pivots at O, 0.12 m above flat ground; axles at wheel height R; L = 0.55 m).
struct Geometry {
  double wheel_radius_m = 0.24;  ///< R (paper)
  double half_track_m = 0.30;    ///< d: half the distance between a pod's two wheels
  /// C_0: central axle midpoint from O, in B. Directly above O at height R above
  /// the ground, O being 0.12 m above the ground.
  Eigen::Vector3d p_OC0_B{0.0, 0.0, 0.12};
  double central_mass_kg = 50.0;
  EndPodGeometry front{Eigen::Vector3d::Zero(), Eigen::Vector3d{0.55, 0.0, 0.12}, 50.0};
  EndPodGeometry rear{Eigen::Vector3d::Zero(), Eigen::Vector3d{-0.55, 0.0, 0.12}, 50.0};
  double friction_mu = 0.6;             ///< wheel-ground friction (paper)
  double gravity_mps2 = 9.8;            ///< g used by the statics checks
  double wheel_rate_limit_radps = 8.0;  ///< per-wheel |theta_dot| limit (motor)
  double wheel_torque_limit_nm = 40.0;  ///< per-wheel |tau| limit (ellipsoid scale)

  /// End pod j: kFrontPod or kRearPod.
  [[nodiscard]] const EndPodGeometry& end_pod(int j) const {
    ROVER_CHECK(j == kFrontPod || j == kRearPod, "Geometry::end_pod: j must be kFrontPod or kRearPod");
    return j == kFrontPod ? front : rear;
  }
  [[nodiscard]] EndPodGeometry& end_pod(int j) {
    ROVER_CHECK(j == kFrontPod || j == kRearPod, "Geometry::end_pod: j must be kFrontPod or kRearPod");
    return j == kFrontPod ? front : rear;
  }
};

/// Passive joint and contact angles of one end pod [rad]. Rotations about y are
/// right-handed (positive = nose down), so they are the negatives of the paper's.
struct EndPodAngles {
  double alpha_rad = 0.0;  ///< pitch joint: R_BP = Ry(alpha) * Rx(beta)
  double beta_rad = 0.0;   ///< roll joint
  double gamma_rad = 0.0;  ///< contact angle: R_PK = Ry(gamma)
};

/// Configuration of the mechanism that the model needs every cycle.
struct Configuration {
  EndPodAngles front;
  EndPodAngles rear;
  double gamma0_rad = 0.0;  ///< central pod's contact angle

  /// End pod j: kFrontPod or kRearPod.
  [[nodiscard]] const EndPodAngles& end_pod(int j) const {
    ROVER_CHECK(j == kFrontPod || j == kRearPod, "Configuration::end_pod: j must be kFrontPod or kRearPod");
    return j == kFrontPod ? front : rear;
  }
  [[nodiscard]] EndPodAngles& end_pod(int j) {
    ROVER_CHECK(j == kFrontPod || j == kRearPod, "Configuration::end_pod: j must be kFrontPod or kRearPod");
    return j == kFrontPod ? front : rear;
  }
};

using WheelRates = Eigen::Matrix<double, 6, 1>;  ///< [rad/s], in the wheel order above

}  // namespace rover::model
