// The axle kinematics both contact-angle designs start from (the inertial filter and the
// odometric observer).
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include "estimator_internal.hpp"
#include "rover/model/screws.hpp"

namespace rover::estimator {
namespace {

// Pod angular velocity relative to the body, in P, for joint rates (MODEL.md R_BP).
Eigen::Vector3d RelativeRate(double beta, double alpha_rate, double beta_rate) {
  return {beta_rate, alpha_rate * std::cos(beta), -alpha_rate * std::sin(beta)};
}

// The slope across the heading (rise to the left) of a pod's x-y plane, R_HP its
// attitude in H: from the plane's normal.
double CrossSlope(const Eigen::Matrix3d& R_HP) {
  const Eigen::Vector3d n_H = R_HP.col(2);
  return -n_H.y() / std::max(1e-3, n_H.z());
}

}  // namespace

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
    k.cross_slope[0] = CrossSlope(R_HB);
    k.R_HP[0] = R_HB;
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
    k.cross_slope[jj] = CrossSlope(R_HP);
    k.R_HP[jj] = R_HP;
  }
  return k;
}

}  // namespace rover::estimator
