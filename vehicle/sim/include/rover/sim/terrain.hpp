#pragma once
// Terrain courses as data (docs/TERRAIN.md): a line-oriented text format, a parser that
// never throws and never crashes, and the built-in courses.
//
// A course is two height profiles along the course axis x: one under the left wheel
// track and one under the right wheel track (z up, x forward, metres). Everything the
// simulator needs from the ground is derived from these two profiles.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rover/common/status.hpp"

namespace rover::sim {

/// One vertex of a piecewise-linear height profile. Two consecutive vertices with the
/// same x make a vertical face (a step).
struct ProfilePoint {
  double x_m = 0.0;
  double z_m = 0.0;
};

/// A parsed terrain course.
struct TerrainCourse {
  std::string name = "unnamed";
  /// Where the simulator puts the body origin O at t = 0, on the course axis [m].
  double start_x_m = 0.0;
  /// Height profiles under the left and right wheel tracks; x non-decreasing, first
  /// vertex at x = 0. Beyond the last vertex the ground continues flat.
  std::vector<ProfilePoint> left;
  std::vector<ProfilePoint> right;

  /// Height of a track at x [m]; on a vertical face the upper height is returned.
  [[nodiscard]] static double HeightAt(const std::vector<ProfilePoint>& track, double x_m);
  /// Course length (x of the last vertex) [m].
  [[nodiscard]] double LengthM() const;
};

/// Parses the text format of docs/TERRAIN.md. A malformed text is kParseError with the
/// message "<source>:<line>: <what>" (line 1-based; `source_name` names the text:
/// "terrain.txt:7: expected a positive step height, got '-2'"). Never throws.
[[nodiscard]] Result<TerrainCourse> ParseTerrain(std::string_view text,
                                                 std::string_view source_name = "<terrain>");

/// Reads and parses a file; an unreadable file is kNotFound ("<path>: cannot open
/// file"), a malformed one as ParseTerrain. Never throws.
[[nodiscard]] Result<TerrainCourse> LoadTerrainFile(const std::string& path);

/// Names of the built-in courses: "flat", "ramp15", "step40", "stairs", "side", "rough".
[[nodiscard]] std::vector<std::string> BuiltinCourseNames();
/// The text of a built-in course (empty if the name is unknown).
[[nodiscard]] std::string BuiltinCourseText(std::string_view name);
/// A built-in course, parsed; kNotFound if the name is unknown.
[[nodiscard]] Result<TerrainCourse> BuiltinCourse(std::string_view name);

}  // namespace rover::sim
