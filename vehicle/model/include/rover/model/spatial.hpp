#pragma once
// Spatial vectors of the kineto-static model (docs/MODEL.md "Conventions").
//
//   Twist  [omega; v]  angular first, referred to a point, expressed in a frame
//   Wrench [m; f]      moment first, referred to a point, expressed in a frame
//
// Pinocchio orders [v; omega]; mixing the two orders corrupts results silently,
// so code reads the halves through angular() / linear(), and single coordinates
// through named axes (twist[kVx]), never by a bare number.
// Everything here is fixed-size and allocation-free.
//
// model::Twist is the one body-twist type of the stack: the model, the vehicle's
// controller, the operator's command sources and the dashboard all use it;
// conversions to and from the IDL messages happen only at the wire (the apps).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>

namespace rover::model {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// Rotation about y by angle_rad, right-handed (positive = nose down): x -> (c, 0, -s).
[[nodiscard]] inline Eigen::Matrix3d RotY(double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  Eigen::Matrix3d r;
  r << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  return r;
}
/// Rotation about x by angle_rad, right-handed.
[[nodiscard]] inline Eigen::Matrix3d RotX(double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  Eigen::Matrix3d r;
  r << 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c;
  return r;
}

/// Skew-symmetric matrix: Skew(p) * a = p x a.
[[nodiscard]] inline Eigen::Matrix3d Skew(const Eigen::Vector3d& p) {
  Eigen::Matrix3d s;
  s << 0.0, -p.z(), p.y(), p.z(), 0.0, -p.x(), -p.y(), p.x(), 0.0;
  return s;
}

/// Coordinates of a twist [omega; v]: twist[kVx] is the x component of v [m/s].
enum TwistAxis : int { kWx = 0, kWy = 1, kWz = 2, kVx = 3, kVy = 4, kVz = 5 };
/// Short names of the twist axes, in TwistAxis order (config keys, messages).
inline constexpr std::array<const char*, 6> kTwistAxisNames{"wx", "wy", "wz", "vx", "vy", "vz"};
/// Coordinates of a wrench [m; f].
enum WrenchAxis : int { kMx = 0, kMy = 1, kMz = 2, kFx = 3, kFy = 4, kFz = 5 };

/// The shared part of the spatial vectors: six coordinates [angular; linear]. `Tag`
/// keeps a twist and a wrench distinct types (adding one to the other, or transforming
/// a wrench with a twist's adjoint, does not compile); Tag::Axis names the coordinates.
template <class Tag>
class SpatialVector {
 public:
  using Axis = typename Tag::Axis;

  SpatialVector() : coeffs_(Vector6::Zero()) {}
  explicit SpatialVector(const Vector6& angular_linear) : coeffs_(angular_linear) {}
  SpatialVector(const Eigen::Vector3d& angular, const Eigen::Vector3d& linear) { coeffs_ << angular, linear; }

  [[nodiscard]] Eigen::VectorBlock<const Vector6, 3> angular() const { return coeffs_.head<3>(); }
  [[nodiscard]] Eigen::VectorBlock<Vector6, 3> angular() { return coeffs_.head<3>(); }
  [[nodiscard]] Eigen::VectorBlock<const Vector6, 3> linear() const { return coeffs_.tail<3>(); }
  [[nodiscard]] Eigen::VectorBlock<Vector6, 3> linear() { return coeffs_.tail<3>(); }
  /// The six coordinates [angular; linear].
  [[nodiscard]] const Vector6& coeffs() const { return coeffs_; }
  [[nodiscard]] Vector6& coeffs() { return coeffs_; }
  /// One coordinate by its named axis (kVx, kWz, ... for a twist).
  [[nodiscard]] double operator[](Axis axis) const { return coeffs_[axis]; }
  [[nodiscard]] double& operator[](Axis axis) { return coeffs_[axis]; }

  [[nodiscard]] static SpatialVector Zero() { return SpatialVector(); }
  /// Every coordinate the same value (kNoData views fill a twist with NaN).
  [[nodiscard]] static SpatialVector Constant(double value) {
    return SpatialVector(Vector6::Constant(value));
  }
  void setZero() { coeffs_.setZero(); }
  [[nodiscard]] bool allFinite() const { return coeffs_.allFinite(); }
  /// Exactly zero in every coordinate (a stop command, not a small motion).
  [[nodiscard]] bool isExactlyZero() const { return (coeffs_.array() == 0.0).all(); }
  friend bool operator==(const SpatialVector& a, const SpatialVector& b) { return a.coeffs_ == b.coeffs_; }
  friend bool operator!=(const SpatialVector& a, const SpatialVector& b) { return !(a == b); }

 private:
  Vector6 coeffs_;
};

struct TwistTag {
  using Axis = TwistAxis;
};
struct WrenchTag {
  using Axis = WrenchAxis;
};
/// Spatial velocity [omega; v] [rad/s; m/s]. As a body twist V_WB_B: the velocity of
/// the body frame B at O relative to the world, expressed in B (docs/MODEL.md).
using Twist = SpatialVector<TwistTag>;
/// Spatial force [m; f] [N m; N].
using Wrench = SpatialVector<WrenchTag>;

/// Reciprocal product (instantaneous power) m.omega + f.v of a wrench and a twist
/// referred to the same point and expressed in the same frame [W].
[[nodiscard]] inline double ReciprocalProduct(const Wrench& F, const Twist& V) {
  return F.angular().dot(V.angular()) + F.linear().dot(V.linear());
}

/// Unit twist of a rotation about the axis (unit direction s) through point p,
/// referred to the origin: [s; p x s].
[[nodiscard]] inline Twist RevoluteTwist(const Eigen::Vector3d& s, const Eigen::Vector3d& p) {
  return Twist(s, p.cross(s));
}
/// Unit twist of a translation along s: [0; s].
[[nodiscard]] inline Twist PrismaticTwist(const Eigen::Vector3d& s) {
  return Twist(Eigen::Vector3d::Zero(), s);
}
/// Wrench of a force f along the line through p, referred to the origin: [p x f; f].
[[nodiscard]] inline Wrench ForceWrench(const Eigen::Vector3d& f, const Eigen::Vector3d& p) {
  return Wrench(p.cross(f), f);
}

/// Rigid transform X_AB: pose of frame B in frame A (R_AB, p_AoBo_A).
/// Composition reads right: X_AC = X_AB * X_BC.
class RigidTransform {
 public:
  RigidTransform() : R_AB_(Eigen::Matrix3d::Identity()), p_AB_A_(Eigen::Vector3d::Zero()) {}
  RigidTransform(const Eigen::Matrix3d& R_AB, const Eigen::Vector3d& p_AB_A) : R_AB_(R_AB), p_AB_A_(p_AB_A) {}

  [[nodiscard]] const Eigen::Matrix3d& rotation() const { return R_AB_; }
  [[nodiscard]] const Eigen::Vector3d& translation() const { return p_AB_A_; }

  [[nodiscard]] RigidTransform operator*(const RigidTransform& X_BC) const {
    return RigidTransform(R_AB_ * X_BC.R_AB_, p_AB_A_ + R_AB_ * X_BC.p_AB_A_);
  }
  [[nodiscard]] RigidTransform inverse() const {
    const Eigen::Matrix3d R_BA = R_AB_.transpose();
    return RigidTransform(R_BA, -(R_BA * p_AB_A_));
  }
  /// Point p_BQ_B -> p_AQ_A.
  [[nodiscard]] Eigen::Vector3d operator*(const Eigen::Vector3d& p_BQ_B) const {
    return p_AB_A_ + R_AB_ * p_BQ_B;
  }

 private:
  Eigen::Matrix3d R_AB_;
  Eigen::Vector3d p_AB_A_;
};

/// Adjoint of X_AB acting on twists: V_A (at Ao, in A) = Ad(X_AB) * V_B (at Bo, in B),
/// Ad = [R 0; [p]R R].
[[nodiscard]] inline Matrix6 Adjoint(const RigidTransform& X_AB) {
  const Eigen::Matrix3d& R = X_AB.rotation();
  Matrix6 ad;
  ad << R, Eigen::Matrix3d::Zero(), Skew(X_AB.translation()) * R, R;
  return ad;
}
/// Co-adjoint of X_AB acting on wrenches: F_A = AdDual(X_AB) * F_B, AdDual = [R [p]R; 0 R]
/// (= Ad(X_AB)^-T, which keeps the reciprocal product invariant).
[[nodiscard]] inline Matrix6 AdjointDual(const RigidTransform& X_AB) {
  const Eigen::Matrix3d& R = X_AB.rotation();
  Matrix6 ad;
  ad << R, Skew(X_AB.translation()) * R, Eigen::Matrix3d::Zero(), R;
  return ad;
}

/// Moves a twist V_B (at Bo, expressed in B) to V_A (at Ao, expressed in A).
[[nodiscard]] inline Twist Transform(const RigidTransform& X_AB, const Twist& V_B) {
  const Eigen::Vector3d omega_A = X_AB.rotation() * V_B.angular();
  return Twist(omega_A, X_AB.rotation() * V_B.linear() + X_AB.translation().cross(omega_A));
}
/// Moves a wrench F_B (at Bo, expressed in B) to F_A (at Ao, expressed in A).
[[nodiscard]] inline Wrench Transform(const RigidTransform& X_AB, const Wrench& F_B) {
  const Eigen::Vector3d f_A = X_AB.rotation() * F_B.linear();
  return Wrench(X_AB.rotation() * F_B.angular() + X_AB.translation().cross(f_A), f_A);
}

/// Refers a wrench given at the origin O to the point Q (same frame): m_Q = m_O - p_OQ x f.
[[nodiscard]] inline Wrench ShiftWrench(const Wrench& F_O, const Eigen::Vector3d& p_OQ) {
  return Wrench(F_O.angular() - p_OQ.cross(F_O.linear()), F_O.linear());
}

}  // namespace rover::model
