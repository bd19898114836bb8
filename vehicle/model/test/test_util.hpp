#pragma once
// Seeded random inputs shared by the model tests.
#include <random>

#include "rover/model/model.hpp"
#include "rover/common/units.hpp"

namespace rover::model::testing {

using rover::kPi;

inline double Uniform(std::mt19937* rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(*rng);
}

inline Eigen::Vector3d RandomVector3(std::mt19937* rng, double half_range) {
  return Eigen::Vector3d(Uniform(rng, -half_range, half_range), Uniform(rng, -half_range, half_range),
                         Uniform(rng, -half_range, half_range));
}

inline Vector6 RandomVector6(std::mt19937* rng, double half_range) {
  Vector6 v;
  for (int i = 0; i < 6; ++i) v(i) = Uniform(rng, -half_range, half_range);
  return v;
}

/// A configuration away from the singularities (all |B_ii| > 0.1 for `geometry`),
/// with beta != 0 so that the general (non-planar) case is exercised.
inline Configuration RandomConfiguration(std::mt19937* rng, const Geometry& geometry) {
  for (;;) {
    Configuration c;
    for (int pod : {kFrontPod, kRearPod}) {
      c.end_pod(pod).alpha_rad = Uniform(rng, -0.6, 0.6);
      c.end_pod(pod).beta_rad = Uniform(rng, -0.5, 0.5);
      c.end_pod(pod).gamma_rad = Uniform(rng, -1.0, 1.0);
    }
    c.gamma0_rad = Uniform(rng, -0.5, 0.5);
    if (ComputeReciprocalSystem(geometry, c).b_diag.minCoeff() > 0.1) return c;
  }
}

/// Pivots away from O and axles with a lateral offset: the general geometry.
inline Geometry RandomGeometry(std::mt19937* rng) {
  Geometry g;
  g.front.p_OJ_B =
      Eigen::Vector3d(Uniform(rng, 0.05, 0.3), Uniform(rng, -0.05, 0.05), Uniform(rng, -0.1, 0.1));
  g.rear.p_OJ_B =
      Eigen::Vector3d(Uniform(rng, -0.3, -0.05), Uniform(rng, -0.05, 0.05), Uniform(rng, -0.1, 0.1));
  g.front.p_JC_P =
      Eigen::Vector3d(Uniform(rng, 0.4, 0.6), Uniform(rng, -0.05, 0.05), Uniform(rng, 0.05, 0.2));
  g.rear.p_JC_P =
      Eigen::Vector3d(Uniform(rng, -0.6, -0.4), Uniform(rng, -0.05, 0.05), Uniform(rng, 0.05, 0.2));
  g.p_OC0_B = Eigen::Vector3d(Uniform(rng, -0.05, 0.05), 0.0, Uniform(rng, 0.05, 0.2));
  return g;
}

inline RigidTransform RandomTransform(std::mt19937* rng) {
  const Eigen::Quaterniond q(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1),
                             Uniform(rng, -1, 1));
  return RigidTransform(q.normalized().toRotationMatrix(), RandomVector3(rng, 2.0));
}

}  // namespace rover::model::testing
