// [geometry] table of the vehicle's TOML configuration -> Geometry.
#include "rover/model/config.hpp"

#include <cmath>
#include <sstream>

namespace rover::model {
namespace {

enum class Bound { kPositive, kNonNegative, kAny };

std::string Describe(const toml::node& node) {
  std::ostringstream os;
  node.visit([&os](const auto& n) { os << n; });
  return os.str();
}

bool ReadScalar(const toml::table& t, const std::string& prefix, const char* key, Bound bound,
                double* out, std::string* error) {
  const toml::node* node = t.get(key);
  if (node == nullptr) return true;
  const std::optional<double> v = node->value<double>();
  if (!v || node->is_boolean()) {
    *error = prefix + key + ": expected a number, got " + Describe(*node);
    return false;
  }
  if (!std::isfinite(*v) || (bound == Bound::kPositive && !(*v > 0.0)) ||
      (bound == Bound::kNonNegative && !(*v >= 0.0))) {
    std::ostringstream os;
    os << prefix << key << ": must be "
       << (bound == Bound::kPositive ? "finite and > 0"
                                     : (bound == Bound::kNonNegative ? "finite and >= 0" : "finite"))
       << ", got " << *v;
    *error = os.str();
    return false;
  }
  *out = *v;
  return true;
}

bool ReadVector3(const toml::table& t, const std::string& prefix, const char* key,
                 Eigen::Vector3d* out, std::string* error) {
  const toml::node* node = t.get(key);
  if (node == nullptr) return true;
  const toml::array* arr = node->as_array();
  if (arr == nullptr || arr->size() != 3) {
    *error = prefix + key + ": expected an array of 3 numbers [x, y, z] in metres, got " +
             Describe(*node);
    return false;
  }
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) {
    const toml::node& e = *arr->get(i);
    const std::optional<double> x = e.value<double>();
    if (!x || e.is_boolean() || !std::isfinite(*x)) {
      *error = prefix + key + "[" + std::to_string(i) + "]: expected a finite number, got " +
               Describe(e);
      return false;
    }
    v(static_cast<Eigen::Index>(i)) = *x;
  }
  *out = v;
  return true;
}

bool CheckKeys(const toml::table& t, const std::string& prefix,
               std::initializer_list<const char*> known, std::string* error) {
  for (const auto& [k, v] : t) {
    bool ok = false;
    for (const char* name : known) ok = ok || k.str() == name;
    if (!ok) {
      std::string list;
      for (const char* name : known) list += std::string(list.empty() ? "" : ", ") + name;
      *error = prefix + std::string(k.str()) + ": unknown key (known: " + list + ")";
      return false;
    }
  }
  return true;
}

bool ReadEndPod(const toml::table& root, const char* name, EndPodGeometry* pod,
                std::string* error) {
  const toml::node* node = root.get(name);
  if (node == nullptr) return true;
  const std::string prefix = std::string("geometry.") + name + ".";
  const toml::table* t = node->as_table();
  if (t == nullptr) {
    *error = std::string("geometry.") + name + ": expected a table";
    return false;
  }
  return CheckKeys(*t, prefix, {"p_OJ_B", "p_JC_P", "mass_kg"}, error) &&
         ReadVector3(*t, prefix, "p_OJ_B", &pod->p_OJ_B, error) &&
         ReadVector3(*t, prefix, "p_JC_P", &pod->p_JC_P, error) &&
         ReadScalar(*t, prefix, "mass_kg", Bound::kNonNegative, &pod->mass_kg, error);
}

}  // namespace

bool LoadGeometryFromToml(const toml::table& t, Geometry* geometry, std::string* error) {
  Geometry g = *geometry;  // commit only if everything parses
  const std::string p = "geometry.";
  const bool ok =
      CheckKeys(t, p,
                {"wheel_radius_m", "half_track_m", "p_OC0_B", "central_mass_kg", "friction_mu",
                 "gravity_mps2", "wheel_rate_limit_radps", "wheel_torque_limit_nm", "front",
                 "rear"},
                error) &&
      ReadScalar(t, p, "wheel_radius_m", Bound::kPositive, &g.wheel_radius_m, error) &&
      ReadScalar(t, p, "half_track_m", Bound::kPositive, &g.half_track_m, error) &&
      ReadVector3(t, p, "p_OC0_B", &g.p_OC0_B, error) &&
      ReadScalar(t, p, "central_mass_kg", Bound::kNonNegative, &g.central_mass_kg, error) &&
      ReadScalar(t, p, "friction_mu", Bound::kPositive, &g.friction_mu, error) &&
      ReadScalar(t, p, "gravity_mps2", Bound::kPositive, &g.gravity_mps2, error) &&
      ReadScalar(t, p, "wheel_rate_limit_radps", Bound::kPositive, &g.wheel_rate_limit_radps,
                 error) &&
      ReadScalar(t, p, "wheel_torque_limit_nm", Bound::kPositive, &g.wheel_torque_limit_nm,
                 error) &&
      ReadEndPod(t, "front", &g.front, error) && ReadEndPod(t, "rear", &g.rear, error);
  if (!ok) return false;
  *geometry = g;
  return true;
}

bool LoadGeometryFromTomlFile(const std::string& path, Geometry* geometry, std::string* error) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ": " << e.description() << " (line " << e.source().begin.line << ")";
    *error = os.str();
    return false;
  }
  const toml::node* node = root.get("geometry");
  if (node == nullptr) return true;
  const toml::table* t = node->as_table();
  if (t == nullptr) {
    *error = path + ": geometry: expected a table";
    return false;
  }
  if (!LoadGeometryFromToml(*t, geometry, error)) {
    *error = path + ": " + *error;
    return false;
  }
  return true;
}

}  // namespace rover::model
