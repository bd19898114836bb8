#pragma once
// Loading the mechanism geometry from the vehicle's TOML configuration. Kept in its
// own target (rover::model_config) so that rover::model stays Eigen-only.
//
// Table layout (every key optional; missing keys keep MODEL.md's defaults; unknown
// keys are errors so that typos do not silently fall back to defaults):
//
//   [geometry]
//   wheel_radius_m = 0.24          # > 0
//   half_track_m = 0.30            # > 0
//   p_OC0_B = [0.0, 0.0, 0.12]     # central axle midpoint from O, in B [m]
//   central_mass_kg = 50.0         # >= 0
//   friction_mu = 0.6              # > 0
//   gravity_mps2 = 9.8             # > 0
//   wheel_rate_limit_radps = 8.0   # > 0
//   wheel_torque_limit_nm = 40.0   # > 0
//   [geometry.front]               # and [geometry.rear]
//   p_OJ_B = [0.0, 0.0, 0.0]       # pivot from O, in B [m]
//   p_JC_P = [0.55, 0.0, 0.12]     # axle midpoint from the pivot, in the pod frame [m]
//   mass_kg = 50.0                 # >= 0
#include <string>

#include <toml++/toml.h>

#include "rover/common/status.hpp"
#include "rover/model/geometry.hpp"

namespace rover::model {

/// Reads the keys above from `geometry_table` (the [geometry] table itself) into
/// *geometry, starting from its current values. On a bad value leaves *geometry
/// unchanged and returns a kInvalidArgument Status such as "geometry.wheel_radius_m:
/// must be finite and > 0, got -0.1".
[[nodiscard]] Status LoadGeometryFromToml(const toml::table& geometry_table, Geometry* geometry);

/// Parses a TOML file and loads its [geometry] table (absent table: defaults kept);
/// errors start with the file's path ("file:line:col: ..." for a syntax error).
[[nodiscard]] Status LoadGeometryFromTomlFile(const std::string& path, Geometry* geometry);

}  // namespace rover::model
