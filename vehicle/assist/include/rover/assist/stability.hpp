#pragma once
// Tip-over stability: the force-angle stability measure of E. G. Papadopoulos and
// D. A. Rey, "A new measure of tipover stability margin for mobile manipulators"
// (IEEE ICRA 1996), docs/ASSIST.md "Tip-over stability". For each edge of the support
// polygon (a tip-over axis), the angle between the net force on the centre of mass and
// the axis normal through it, signed + while the force points inside, times the
// force's moment arm about that axis and its magnitude; the measure is the smallest
// over the edges, and the rover tips over the edge where it reaches zero. Pure, fixed
// sizes, no allocation.
#include <Eigen/Core>

#include <array>
#include <cstddef>

#include "rover/model/geometry.hpp"

namespace rover::assist {

inline constexpr std::size_t kMaxContacts = 6;

struct ForceAngleResult {
  bool valid = false;      ///< at least three contacts spanning an area
  double measure = 0.0;    ///< min over the edges of theta |d| |f| [N m]
  double angle_rad = 0.0;  ///< theta of that edge: the tilt left before tipping over it
  int edge = -1;           ///< index into the hull (0 = from hull[0] to hull[1])
  std::array<Eigen::Vector3d, kMaxContacts> hull{};  ///< counter-clockwise seen from above
  int hull_size = 0;
};

/// contacts: the ground contact points (any order, z up); com: the centre of mass; f:
/// the net force on it (gravity, plus inertial forces if any) [N].
[[nodiscard]] ForceAngleResult ForceAngle(const std::array<Eigen::Vector3d, kMaxContacts>& contacts,
                                          int n_contacts, const Eigen::Vector3d& com,
                                          const Eigen::Vector3d& f);

/// The force-angle measure of the rover on its six wheels under gravity, in any frame
/// with z up: pods [central, front, rear] with axle midpoints p_C and contact frames R_K
/// (x the traction direction, y along the axle, z the contact normal); each pod's two
/// contacts a wheel radius below its wheel centres (half a track along y from p_C)
/// along its normal, each pod's mass at its axle midpoint (the body's with the central
/// pod's). The one tip-over computation of the predictor and of its scorers.
[[nodiscard]] ForceAngleResult RoverForceAngle(const model::Geometry& geometry,
                                               const std::array<Eigen::Vector3d, 3>& p_C,
                                               const std::array<Eigen::Matrix3d, 3>& R_K);

}  // namespace rover::assist
