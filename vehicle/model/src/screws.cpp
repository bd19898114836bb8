// Limb twist systems and reciprocal wrenches (docs/MODEL.md, paper eqs. 5-9).
#include "rover/model/screws.hpp"

#include <Eigen/SVD>
#include <cmath>

#include "rover/common/status.hpp"

namespace rover::model {
namespace {

// Cross products below this (relative) mean the reciprocal space of a row is not
// one-dimensional; only exactly dependent screws get there (e.g. gamma = -90 deg).
constexpr double kDegenerateRelTol = 1e-9;

// Orders a reciprocal wrench so that B_ii = W o $i > 0.
void OrientPositive(Wrench* W, double* b_ii) {
  if (*b_ii < 0.0) {
    W->coeffs() = -W->coeffs();
    *b_ii = -*b_ii;
  }
}

void FillD(ReciprocalSystem* rs) {
  for (int i = 0; i < 6; ++i) {
    rs->D.row(i) = rs->rows[static_cast<std::size_t>(i)].coeffs().transpose();
  }
}

// Central limb: the paper's choice in its three-dimensional reciprocal space:
// W30 unit couple about z_K0, W40 unit force along x_K0 through G0 (both B_ii = 1).
void CentralRows(const PodFrames& f, ReciprocalSystem* rs) {
  const Eigen::Vector3d z_K = f.X_BK.rotation().col(2);
  const Eigen::Vector3d x_K = f.X_BK.rotation().col(0);
  const auto i3 = static_cast<std::size_t>(QaIndex(kCentralPod, 3));
  const auto i4 = static_cast<std::size_t>(QaIndex(kCentralPod, 4));
  rs->rows[i3] = Wrench(z_K, Eigen::Vector3d::Zero());
  rs->rows[i4] = ForceWrench(x_K, f.p_OG_B);
  rs->b_diag(static_cast<Eigen::Index>(i3)) = 1.0;
  rs->b_diag(static_cast<Eigen::Index>(i4)) = 1.0;
}

}  // namespace

RigidTransform PodFrameInBody(const Geometry& geometry, const Configuration& config, int pod) {
  ROVER_CHECK(pod >= 0 && pod < 3, "PodFrameInBody: pod must be 0 (central), 1 (front) or 2 (rear)");
  if (pod == kCentralPod) return RigidTransform(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  return RigidTransform(PodRotation(config.end_pod(pod)), geometry.end_pod(pod).p_OJ_B);
}

PodFrames ComputePodFrames(const Geometry& geometry, const Configuration& config, int pod) {
  ROVER_CHECK(pod >= 0 && pod < 3, "ComputePodFrames: pod must be 0 (central), 1 (front) or 2 (rear)");
  PodFrames f;
  if (pod == kCentralPod) {
    f.p_OJ_B = Eigen::Vector3d::Zero();
    f.x_link_B = Eigen::Vector3d::UnitX();
    f.p_OC_B = geometry.p_OC0_B;
    f.X_BK = RigidTransform(RotY(config.gamma0_rad), f.p_OC_B);
  } else {
    const EndPodGeometry& g = geometry.end_pod(pod);
    const EndPodAngles& q = config.end_pod(pod);
    const Eigen::Matrix3d R_BP = PodRotation(q);
    f.p_OJ_B = g.p_OJ_B;
    // L, the link between the two joints, is turned by the pitch joint only; Rx(beta)
    // keeps x, so R_BP's first column is exactly Ry(alpha)'s (no second sin/cos).
    f.x_link_B = R_BP.col(0);
    f.p_OC_B = g.p_OJ_B + R_BP * g.p_JC_P;
    f.X_BK = RigidTransform(R_BP * RotY(q.gamma_rad), f.p_OC_B);
  }
  f.p_OG_B = f.p_OC_B - geometry.wheel_radius_m * f.X_BK.rotation().col(2);
  return f;
}

LimbScrews ComputeLimbScrews(const Geometry& geometry, const Configuration& config, int pod) {
  const PodFrames f = ComputePodFrames(geometry, config, pod);
  LimbScrews s;
  // Unit twists in K (origin C, MODEL.md table), moved into B at O by Ad(X_BK).
  const Eigen::Vector3d p_CG_K(0.0, 0.0, -geometry.wheel_radius_m);
  s.screws[0] = Transform(f.X_BK, PrismaticTwist(Eigen::Vector3d::UnitY()));
  s.screws[1] = Transform(f.X_BK, RevoluteTwist(Eigen::Vector3d::UnitY(), p_CG_K));
  s.screws[2] = Transform(f.X_BK, RevoluteTwist(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero()));
  s.screws[3] = Transform(f.X_BK, PrismaticTwist(Eigen::Vector3d::UnitX()));
  if (pod == kCentralPod) {
    s.count = 4;
  } else {
    s.screws[4] = RevoluteTwist(Eigen::Vector3d::UnitY(), f.p_OJ_B);
    s.screws[5] = RevoluteTwist(f.x_link_B, f.p_OJ_B);
    s.count = 6;
  }
  return s;
}

ReciprocalSystem ComputeReciprocalSystem(const Geometry& geometry, const Configuration& config) {
  ReciprocalSystem rs;
  CentralRows(ComputePodFrames(geometry, config, kCentralPod), &rs);

  for (int pod : {kFrontPod, kRearPod}) {
    const PodFrames f = ComputePodFrames(geometry, config, pod);
    const Eigen::Matrix3d& R_BK = f.X_BK.rotation();
    const Eigen::Vector3d x_K = R_BK.col(0);
    const Eigen::Vector3d y_K = R_BK.col(1);
    const Eigen::Vector3d z_K = R_BK.col(2);
    // Reciprocal to both joint rotations through J: the couple at J is along
    // u = y_B x x_link (unit, the two axes being orthogonal).
    const Eigen::Vector3d u = Eigen::Vector3d::UnitY().cross(f.x_link_B);
    const Eigen::Vector3d p_GJ = f.p_OJ_B - f.p_OG_B;
    const Eigen::Vector3d p_CJ = f.p_OJ_B - f.p_OC_B;
    // Moment about G of the force part, projected on y_K ($2 condition), and about C
    // projected on z_K ($3 condition), per unit force along x_K / z_K.
    const double k_u_y = u.dot(y_K);
    const double k_x_y = p_GJ.cross(x_K).dot(y_K);
    const double k_z_y = p_GJ.cross(z_K).dot(y_K);
    const double k_u_z = u.dot(z_K);
    const double k_x_z = p_CJ.cross(x_K).dot(z_K);

    // W3 = [a u; c z_K] at J: f along z_K is reciprocal to $1 and $4; $2 gives
    // a k_u_y + c k_z_y = 0.
    const auto i3 = static_cast<std::size_t>(QaIndex(pod, 3));
    {
      double a = k_z_y;
      double c = -k_u_y;
      const double n = std::hypot(a, c);
      if (n <= kDegenerateRelTol * (1.0 + p_GJ.norm())) {
        a = 1.0;
        c = 0.0;
        rs.degenerate_rows = static_cast<std::uint8_t>(rs.degenerate_rows | (1U << i3));
      } else {
        a /= n;
        c /= n;
      }
      const Eigen::Vector3d f_B = c * z_K;
      Wrench W(a * u + f.p_OJ_B.cross(f_B), f_B);  // m_O = m_J + p_OJ x f
      // B33 = W o $3, $3 = [z_K; p_OC x z_K]
      double b = ReciprocalProduct(W, RevoluteTwist(z_K, f.p_OC_B));
      OrientPositive(&W, &b);
      rs.rows[i3] = W;
      rs.b_diag(static_cast<Eigen::Index>(i3)) = b;
    }
    // W4 = [a u; b1 x_K + b3 z_K] at J: f has no y_K part ($1); ($2) and ($3) give
    // two linear conditions on (a, b1, b3): the solution is their cross product.
    const auto i4 = static_cast<std::size_t>(QaIndex(pod, 4));
    {
      const Eigen::Vector3d e2(k_u_y, k_x_y, k_z_y);
      const Eigen::Vector3d e3(k_u_z, k_x_z, 0.0);
      Eigen::Vector3d s = e2.cross(e3);
      const double n = s.norm();
      Eigen::Vector3d m_J;
      Eigen::Vector3d f_B;
      if (n <= kDegenerateRelTol * e2.norm() * (1.0 + e3.norm())) {
        // Limit of the regular case for p_JC_P.y = 0: the force along G J.
        Eigen::Vector3d dir = p_GJ - p_GJ.dot(y_K) * y_K;
        dir = dir.norm() > 0.0 ? Eigen::Vector3d(dir.normalized()) : x_K;
        m_J.setZero();
        f_B = dir;
        rs.degenerate_rows = static_cast<std::uint8_t>(rs.degenerate_rows | (1U << i4));
      } else {
        s /= n;
        m_J = s(0) * u;
        f_B = s(1) * x_K + s(2) * z_K;
      }
      Wrench W(m_J + f.p_OJ_B.cross(f_B), f_B);
      double b = W.linear().dot(x_K);  // B44 = W o $4, $4 = [0; x_K]
      OrientPositive(&W, &b);
      rs.rows[i4] = W;
      rs.b_diag(static_cast<Eigen::Index>(i4)) = b;
    }
  }
  FillD(&rs);
  return rs;
}

ReciprocalSystem ComputeReciprocalSystemNumeric(const Geometry& geometry, const Configuration& config) {
  ReciprocalSystem rs;
  CentralRows(ComputePodFrames(geometry, config, kCentralPod), &rs);
  for (int pod : {kFrontPod, kRearPod}) {
    const PodFrames f = ComputePodFrames(geometry, config, pod);
    const LimbScrews limb = ComputeLimbScrews(geometry, config, pod);
    for (int actuated : {3, 4}) {
      // Rows: the five other twists (and a zero row to keep the SVD square), so that
      // A w = 0 states W o $k = 0 for all k != actuated.
      Matrix6 A = Matrix6::Zero();
      int r = 0;
      for (int k = 1; k <= 6; ++k) {
        if (k == actuated) continue;
        A.row(r++) = limb.screws[static_cast<std::size_t>(k - 1)].coeffs().transpose();
      }
      const Eigen::JacobiSVD<Matrix6> svd(A, Eigen::ComputeFullV);
      const auto i = static_cast<std::size_t>(QaIndex(pod, actuated));
      if (svd.singularValues()(4) <= kDegenerateRelTol * svd.singularValues()(0)) {
        rs.degenerate_rows = static_cast<std::uint8_t>(rs.degenerate_rows | (1U << i));
      }
      Wrench W{Vector6(svd.matrixV().col(5))};
      W.coeffs() /= ShiftWrench(W, f.p_OJ_B).coeffs().norm();  // unit 6-norm at J
      double b = ReciprocalProduct(W, limb.screws[static_cast<std::size_t>(actuated - 1)]);
      OrientPositive(&W, &b);
      rs.rows[i] = W;
      rs.b_diag(static_cast<Eigen::Index>(i)) = b;
    }
  }
  FillD(&rs);
  return rs;
}

}  // namespace rover::model
