#include "rover/sim/sim_wire.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstddef>

namespace rover::sim {
namespace {

void Set(msg::Vector3& v, const Eigen::Vector3d& value) {
  v.x(value.x());
  v.y(value.y());
  v.z(value.z());
}

void ToWire(const model::EndPodAngles& a, msg::EndPodTruth* out) {
  out->alpha_rad(a.alpha_rad);
  out->beta_rad(a.beta_rad);
  out->gamma_rad(a.gamma_rad);
}

}  // namespace

void ToWire(const GroundTruth& truth, const std::string& vehicle_id, int64_t stamp_ns, uint64_t seq,
            msg::SimTruth* out) {
  out->vehicle_id(vehicle_id);
  out->stamp_ns(stamp_ns);
  out->seq(seq);
  out->sim_time_s(truth.time_s);
  ToWire(truth.config.front, &out->front());
  ToWire(truth.config.rear, &out->rear());
  out->gamma0_rad(truth.config.gamma0_rad);
  out->central_clearance_m(truth.central_clearance_m);
  Set(out->position_w_m(), truth.X_WB.translation());
  const Eigen::Quaterniond q(truth.X_WB.rotation());
  out->orientation_wb().w(q.w());
  out->orientation_wb().x(q.x());
  out->orientation_wb().y(q.y());
  out->orientation_wb().z(q.z());
  Set(out->twist().angular_radps(), truth.w_WB_B);
  Set(out->twist().linear_mps(), truth.v_WO_B);
  out->course_x_m(truth.course_x_m);
  // The simulator indexes pods [central, front, rear]; the wire uses the wheel order.
  // Its slip is the axle's rolled speed minus the wheels' (PodSlip); the wire's is the
  // state's convention, wheels minus axle, so that estimate and truth plot alike.
  constexpr std::array<std::size_t, 3> kWirePod{1, 0, 2};
  for (std::size_t k = 0; k < 3; ++k) {
    out->in_contact()[k] = truth.in_contact[kWirePod[k]];
    out->pod_slip_mps()[k] = -truth.slip[kWirePod[k]].longitudinal_mps;
    out->pod_yaw_slip_radps()[k] = truth.slip[kWirePod[k]].yaw_radps;
  }
  for (std::size_t i = 0; i < 6; ++i) {
    out->no_slip_wheel_rate_radps()[i] = truth.no_slip_wheel_rates_radps[static_cast<Eigen::Index>(i)];
  }
}

void ToWire(const TerrainCourse& course, double start_x_m, const std::string& course_label,
            const std::string& vehicle_id, int64_t stamp_ns, msg::TerrainProfile* out) {
  out->vehicle_id(vehicle_id);
  out->stamp_ns(stamp_ns);
  out->course(course_label);
  // The simulator's W starts at the body's start on the course (x along the unrolled
  // track), so the profile is shifted into W as well.
  const double start = std::isnan(start_x_m) ? course.start_x_m : start_x_m;
  out->x_m().clear();
  out->z_m().clear();
  out->x_m().reserve(course.left.size());
  out->z_m().reserve(course.left.size());
  for (const ProfilePoint& p : course.left) {
    out->x_m().push_back(p.x_m - start);
    out->z_m().push_back(p.z_m);
  }
}

}  // namespace rover::sim
