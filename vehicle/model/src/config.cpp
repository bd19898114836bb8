// [geometry] table of the vehicle's TOML configuration -> Geometry, with the project's
// typed TOML readers (rover/common/toml_config.hpp).
#include "rover/model/config.hpp"

#include <array>

#include "rover/common/toml_config.hpp"

namespace rover::model {
namespace {
using config::CheckKnownKeys;
using config::ReadNonNegative;
using config::ReadPositive;

Status ReadVector3(const toml::table& t, std::string_view prefix, std::string_view key,
                   Eigen::Vector3d* out) {
  std::array<double, 3> v{out->x(), out->y(), out->z()};
  ROVER_RETURN_IF_ERROR(config::ReadVector3(t, prefix, key, &v));
  *out = Eigen::Vector3d(v[0], v[1], v[2]);
  return Status::Ok();
}

Status ReadEndPod(const toml::table& root, const char* name, EndPodGeometry* pod) {
  const toml::node* node = root.get(name);
  if (node == nullptr) return Status::Ok();
  const std::string prefix = std::string("geometry.") + name;
  const toml::table* t = node->as_table();
  if (t == nullptr) return Status(StatusCode::kInvalidArgument, prefix + ": expected a table");
  return FirstError({CheckKnownKeys(*t, prefix, {"p_OJ_B", "p_JC_P", "mass_kg"}),
                     ReadVector3(*t, prefix, "p_OJ_B", &pod->p_OJ_B),
                     ReadVector3(*t, prefix, "p_JC_P", &pod->p_JC_P),
                     ReadNonNegative(*t, prefix, "mass_kg", &pod->mass_kg)});
}

}  // namespace

Status LoadGeometryFromToml(const toml::table& t, Geometry* geometry) {
  Geometry g = *geometry;  // commit only if everything parses
  const std::string p = "geometry";
  ROVER_RETURN_IF_ERROR(FirstError(
      {CheckKnownKeys(t, p,
                      {"wheel_radius_m", "half_track_m", "p_OC0_B", "central_mass_kg", "friction_mu",
                       "gravity_mps2", "wheel_rate_limit_radps", "wheel_torque_limit_nm", "front", "rear"}),
       ReadPositive(t, p, "wheel_radius_m", &g.wheel_radius_m),
       ReadPositive(t, p, "half_track_m", &g.half_track_m), ReadVector3(t, p, "p_OC0_B", &g.p_OC0_B),
       ReadNonNegative(t, p, "central_mass_kg", &g.central_mass_kg),
       ReadPositive(t, p, "friction_mu", &g.friction_mu), ReadPositive(t, p, "gravity_mps2", &g.gravity_mps2),
       ReadPositive(t, p, "wheel_rate_limit_radps", &g.wheel_rate_limit_radps),
       ReadPositive(t, p, "wheel_torque_limit_nm", &g.wheel_torque_limit_nm),
       ReadEndPod(t, "front", &g.front), ReadEndPod(t, "rear", &g.rear)}));
  *geometry = g;
  return Status::Ok();
}

Status LoadGeometryFromTomlFile(const std::string& path, Geometry* geometry) {
  auto root = config::ParseFile(path);
  if (!root.ok()) return root.status();
  const toml::node* node = root->get("geometry");
  if (node == nullptr) return Status::Ok();
  const toml::table* t = node->as_table();
  if (t == nullptr) return Status(StatusCode::kInvalidArgument, path + ": geometry: expected a table");
  return Annotate(LoadGeometryFromToml(*t, geometry), path);
}

}  // namespace rover::model
