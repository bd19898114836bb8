// The force-angle stability measure (docs/ASSIST.md "Tip-over stability").
#include "rover/assist/stability.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace rover::assist {
namespace {

double Cross2(const Eigen::Vector3d& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Andrew's monotone chain on the horizontal projection: counter-clockwise, collinear
// points dropped (a wheel on the edge between two others is not a corner).
int Hull(std::array<Eigen::Vector3d, kMaxContacts> p, int n,
         std::array<Eigen::Vector3d, kMaxContacts>* hull) {
  std::sort(p.begin(), p.begin() + n, [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::array<Eigen::Vector3d, 2 * kMaxContacts> h{};
  int k = 0;
  for (int i = 0; i < n; ++i) {
    while (k >= 2 && Cross2(h[k - 2], h[k - 1], p[i]) <= 1e-12) --k;
    h[k++] = p[i];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {
    while (k >= lower && Cross2(h[k - 2], h[k - 1], p[i]) <= 1e-12) --k;
    h[k++] = p[i];
  }
  const int m = std::max(0, k - 1);
  for (int i = 0; i < m && i < static_cast<int>(kMaxContacts); ++i) (*hull)[i] = h[i];
  return std::min(m, static_cast<int>(kMaxContacts));
}

}  // namespace

ForceAngleResult ForceAngle(const std::array<Eigen::Vector3d, kMaxContacts>& contacts, int n_contacts,
                            const Eigen::Vector3d& com, const Eigen::Vector3d& f) {
  ForceAngleResult out;
  const int n = std::clamp(n_contacts, 0, static_cast<int>(kMaxContacts));
  if (n < 3 || !com.allFinite() || !f.allFinite() || f.norm() <= 0.0) return out;
  for (int i = 0; i < n; ++i) {
    if (!contacts[i].allFinite()) return out;
  }
  out.hull_size = Hull(contacts, n, &out.hull);
  if (out.hull_size < 3) return out;
  out.valid = true;
  out.measure = std::numeric_limits<double>::infinity();
  for (int i = 0; i < out.hull_size; ++i) {
    const Eigen::Vector3d& p0 = out.hull[i];
    const Eigen::Vector3d& p1 = out.hull[(i + 1) % out.hull_size];
    const Eigen::Vector3d a = (p1 - p0).normalized();
    const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - a * a.transpose();
    const Eigen::Vector3d l = across * (p1 - com);  // from the centre of mass to the axis
    const Eigen::Vector3d f_i = across * f;         // the force's part that turns about it
    if (l.norm() < 1e-9 || f_i.norm() < 1e-9) continue;
    const double c = std::clamp(f_i.normalized().dot(l.normalized()), -1.0, 1.0);
    // Counter-clockwise edges: the force keeps the rover down while its moment about
    // the axis points against a.
    const double sign = ((com - p0).cross(f)).dot(a) < 0.0 ? 1.0 : -1.0;
    const double theta = sign * std::acos(c);
    const Eigen::Vector3d fh = f_i.normalized();
    const Eigen::Vector3d d = -l + l.dot(fh) * fh;  // the force's moment arm about the axis
    const double beta = theta * d.norm() * f.norm();
    if (beta < out.measure) {
      out.measure = beta;
      out.angle_rad = theta;
      out.edge = i;
    }
  }
  if (out.edge < 0) out.valid = false;
  return out;
}

ForceAngleResult RoverForceAngle(const model::Geometry& geometry, const std::array<Eigen::Vector3d, 3>& p_C,
                                 const std::array<Eigen::Matrix3d, 3>& R_K) {
  std::array<Eigen::Vector3d, kMaxContacts> contacts{};
  const double mass[3] = {geometry.central_mass_kg, geometry.front.mass_kg, geometry.rear.mass_kg};
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < 3; ++j) {
    for (std::size_t w = 0; w < 2; ++w) {
      const Eigen::Vector3d centre =
          p_C[j] +
          R_K[j] * Eigen::Vector3d(0.0, w == 0 ? geometry.half_track_m : -geometry.half_track_m, 0.0);
      contacts[2 * j + w] = centre - R_K[j] * Eigen::Vector3d(0.0, 0.0, geometry.wheel_radius_m);
    }
    com += mass[j] * p_C[j];
  }
  const double total_kg = mass[0] + mass[1] + mass[2];
  com /= total_kg;
  return ForceAngle(contacts, 6, com, Eigen::Vector3d(0.0, 0.0, -total_kg * geometry.gravity_mps2));
}

}  // namespace rover::assist
