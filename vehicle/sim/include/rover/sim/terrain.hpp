#pragma once
// Terrain courses as data (docs/TERRAIN.md): a line-oriented text format, a parser that
// never throws and never crashes, and the built-in courses of issue 4.
//
// A course is two height profiles along the course axis x: one under the left wheel
// track and one under the right wheel track (z up, x forward, metres). Everything the
// simulator needs from the ground is derived from these two profiles.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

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

/// Value-or-error of the parser. `error` reads "<source>:<line>: <what>".
struct TerrainParseResult {
  std::optional<TerrainCourse> course;
  std::string error;
  int error_line = 0;  ///< 1-based line of the error, 0 when ok
  [[nodiscard]] bool ok() const { return course.has_value(); }
};

/// Parses the text format of docs/TERRAIN.md. `source_name` prefixes error messages
/// ("terrain.txt:7: expected a positive step height, got '-2'"). Never throws.
[[nodiscard]] TerrainParseResult ParseTerrain(std::string_view text,
                                              std::string_view source_name = "<terrain>");

/// Reads and parses a file; an unreadable file is an error with line 0. Never throws.
[[nodiscard]] TerrainParseResult LoadTerrainFile(const std::string& path);

/// Names of the built-in courses: "flat", "ramp15", "step40", "stairs", "side", "rough".
[[nodiscard]] std::vector<std::string> BuiltinCourseNames();
/// The text of a built-in course (empty if the name is unknown).
[[nodiscard]] std::string BuiltinCourseText(std::string_view name);
/// A built-in course, parsed; error if the name is unknown.
[[nodiscard]] TerrainParseResult BuiltinCourse(std::string_view name);

}  // namespace rover::sim
