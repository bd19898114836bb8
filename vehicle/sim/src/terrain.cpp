// Terrain text format parser and built-in courses (docs/TERRAIN.md).
#include "rover/sim/terrain.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <random>
#include <sstream>
#include <system_error>

#include "rover/common/file.hpp"
#include "rover/common/units.hpp"

namespace rover::sim {
namespace {

using rover::kPi;
// Bounds that keep a course physically meaningful and its memory bounded, whatever
// the input: the simulator samples the course every few millimetres.
constexpr double kMaxCourseLengthM = 200.0;
constexpr double kMaxHeightM = 5.0;
constexpr int kMaxStairs = 100;

struct Line {
  int number = 0;
  std::vector<std::string_view> tokens;
};

std::vector<std::string_view> Tokenize(std::string_view line) {
  std::vector<std::string_view> out;
  const std::size_t hash = line.find('#');
  if (hash != std::string_view::npos) line = line.substr(0, hash);
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

// Printable echo of a token in an error message (binary garbage must not leak out).
std::string Echo(std::string_view token) {
  std::string s;
  for (char c : token.substr(0, 40)) {
    const auto u = static_cast<unsigned char>(c);
    s.push_back(u >= 0x20 && u < 0x7f ? c : '?');
  }
  if (token.size() > 40) s += "...";
  return s;
}

bool ParseDouble(std::string_view token, double* value) {
  double v = 0.0;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr != last || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

bool ParseInt(std::string_view token, std::int64_t* value) {
  std::int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
  if (ec != std::errc() || ptr != token.data() + token.size()) return false;
  *value = v;
  return true;
}

class Builder {
 public:
  explicit Builder(std::string_view source) : source_(source) {
    course_.left.push_back({0.0, 0.0});
    course_.right.push_back({0.0, 0.0});
    course_.start_x_m = 1.0;
  }

  Result<TerrainCourse> Run(std::string_view text) {
    int number = 0;
    std::size_t pos = 0;
    while (pos <= text.size()) {
      std::size_t end = text.find('\n', pos);
      if (end == std::string_view::npos) end = text.size();
      ++number;
      const std::string_view raw = text.substr(pos, end - pos);
      Line line{number, Tokenize(raw)};
      if (!line.tokens.empty() && !Handle(line)) return Status(StatusCode::kParseError, error_);
      if (end == text.size()) break;
      pos = end + 1;
    }
    return Result<TerrainCourse>(std::move(course_));
  }

 private:
  bool Error(int line, const std::string& what) {
    error_ = std::string(source_) + ":" + std::to_string(line) + ": " + what;
    return false;
  }

  bool Arity(const Line& l, std::size_t first, std::size_t min_args, std::size_t max_args,
             const char* usage) {
    const std::size_t n = l.tokens.size() - first;
    if (n < min_args || n > max_args) {
      return Error(l.number, std::string("expected '") + usage + "', got " + std::to_string(n) + " argument" +
                                 (n == 1 ? "" : "s"));
    }
    return true;
  }

  // A number with a range check; `what` names the quantity in the message.
  bool Number(const Line& l, std::size_t index, const char* what, double lo, double hi, bool lo_open,
              double* out) {
    const std::string_view tok = l.tokens[index];
    double v = 0.0;
    if (!ParseDouble(tok, &v)) {
      return Error(l.number, std::string("expected ") + what + ", got '" + Echo(tok) + "'");
    }
    if ((lo_open ? v <= lo : v < lo) || v > hi) {
      return Error(l.number, std::string("expected ") + what + ", got '" + Echo(tok) + "'");
    }
    *out = v;
    return true;
  }

  bool Extend(const Line& l, double length_m) {
    if (X() + length_m > kMaxCourseLengthM + 1e-9) {
      return Error(l.number,
                   "course longer than " + std::to_string(static_cast<int>(kMaxCourseLengthM)) + " m");
    }
    return true;
  }

  [[nodiscard]] double X() const { return course_.left.back().x_m; }
  void Add(double x, double z_left, double z_right) {
    course_.left.push_back({x, z_left});
    course_.right.push_back({x, z_right});
  }
  void AddBoth(double x, double z) { Add(x, z, z); }
  [[nodiscard]] double Z() const { return 0.5 * (course_.left.back().z_m + course_.right.back().z_m); }

  bool Handle(const Line& l) {
    const std::string_view cmd = l.tokens[0];
    std::size_t first = 1;
    if (cmd == "name") {
      if (!Arity(l, 1, 1, 1, "name <identifier>")) return false;
      course_.name = std::string(l.tokens[1]);
      return true;
    }
    if (cmd == "start") {
      if (!Arity(l, 1, 1, 1, "start <x_m>")) return false;
      return Number(l, 1, "a start position in [-50, 200] m", -50.0, 200.0, false, &course_.start_x_m);
    }
    std::string_view kind = cmd;
    if (cmd == "segment") {
      if (l.tokens.size() < 2) return Error(l.number, "expected 'segment <kind> ...'");
      kind = l.tokens[1];
      first = 2;
    }
    if (kind == "flat") return Flat(l, first);
    if (kind == "ramp") return Ramp(l, first);
    if (kind == "step" || kind == "drop") return StepOrDrop(l, first, kind);
    if (kind == "stairs") return Stairs(l, first);
    if (kind == "side") return Side(l, first);
    if (kind == "rough") return Rough(l, first);
    return Error(l.number, "unknown directive '" + Echo(cmd) + "'");
  }

  // A level segment: flat <length_m>.
  bool Flat(const Line& l, std::size_t first) {
    if (!Arity(l, first, 1, 1, "flat <length_m>")) return false;
    double len = 0.0;
    if (!Number(l, first, "a positive flat length", 0.0, kMaxCourseLengthM, true, &len)) return false;
    if (!Extend(l, len)) return false;
    AddBoth(X() + len, Z());
    return true;
  }

  // A constant slope: ramp <length_m> <angle_deg>.
  bool Ramp(const Line& l, std::size_t first) {
    if (!Arity(l, first, 2, 2, "ramp <length_m> <angle_deg>")) return false;
    double len = 0.0;
    double deg = 0.0;
    if (!Number(l, first, "a positive ramp length", 0.0, kMaxCourseLengthM, true, &len)) return false;
    if (!Number(l, first + 1, "a ramp angle in (-60, 60) deg", -60.0, 60.0, true, &deg)) return false;
    if (deg >= 60.0)
      return Error(l.number,
                   "expected a ramp angle in (-60, 60) deg, got '" + Echo(l.tokens[first + 1]) + "'");
    if (!Extend(l, len)) return false;
    const double z = Z() + len * std::tan(deg * kPi / 180.0);
    if (std::abs(z) > kMaxHeightM * 20.0) return Error(l.number, "ramp climbs too high");
    AddBoth(X() + len, z);
    return true;
  }

  // A vertical riser up (step) or down (drop): step|drop <height_m>.
  bool StepOrDrop(const Line& l, std::size_t first, std::string_view kind) {
    if (!Arity(l, first, 1, 1, kind == "step" ? "step <height_m>" : "drop <height_m>")) return false;
    double h = 0.0;
    const char* what = kind == "step" ? "a positive step height" : "a positive drop height";
    if (!Number(l, first, what, 0.0, kMaxHeightM, true, &h)) return false;
    AddBoth(X(), Z() + (kind == "step" ? h : -h));
    return true;
  }

  // n risers, each followed by a tread: stairs <n> <rise_m> <tread_m>.
  bool Stairs(const Line& l, std::size_t first) {
    if (!Arity(l, first, 3, 3, "stairs <n> <rise_m> <tread_m>")) return false;
    std::int64_t n = 0;
    if (!ParseInt(l.tokens[first], &n) || n < 1 || n > kMaxStairs) {
      return Error(l.number, "expected a number of stairs in [1, " + std::to_string(kMaxStairs) + "], got '" +
                                 Echo(l.tokens[first]) + "'");
    }
    double rise = 0.0;
    double tread = 0.0;
    if (!Number(l, first + 1, "a positive stair rise", 0.0, kMaxHeightM, true, &rise)) return false;
    if (!Number(l, first + 2, "a positive stair tread", 0.0, kMaxCourseLengthM, true, &tread)) {
      return false;
    }
    if (!Extend(l, static_cast<double>(n) * tread)) return false;
    for (std::int64_t i = 0; i < n; ++i) {
      AddBoth(X(), Z() + rise);
      AddBoth(X() + tread, Z());
    }
    return true;
  }

  // One track raised (or lowered) over a length, with optional ramps:
  // side <left|right> <height_m> <length_m> [ramp_m].
  bool Side(const Line& l, std::size_t first) {
    if (!Arity(l, first, 3, 4, "side <left|right> <height_m> <length_m> [ramp_m]")) return false;
    const std::string_view which = l.tokens[first];
    if (which != "left" && which != "right") {
      return Error(l.number, "expected 'left' or 'right', got '" + Echo(which) + "'");
    }
    double h = 0.0;
    double len = 0.0;
    double ramp = 0.0;
    if (!Number(l, first + 1, "a side height in [-1, 1] m", -1.0, 1.0, false, &h)) return false;
    if (!Number(l, first + 2, "a positive side length", 0.0, kMaxCourseLengthM, true, &len)) return false;
    if (l.tokens.size() - first == 4 &&
        !Number(l, first + 3, "a side ramp length in [0, length/2]", 0.0, 0.5 * len, false, &ramp)) {
      return false;
    }
    if (!Extend(l, len)) return false;
    const double x0 = X();
    const double z = Z();
    const bool left = which == "left";
    const double zl = left ? z + h : z;
    const double zr = left ? z : z + h;
    Add(x0 + ramp, zl, zr);
    Add(x0 + len - ramp, zl, zr);
    AddBoth(x0 + len, z);
    return true;
  }

  // Seeded rough ground: rough <seed> <amplitude_m> <wavelength_m> <length_m>.
  bool Rough(const Line& l, std::size_t first) {
    if (!Arity(l, first, 4, 4, "rough <seed> <amplitude_m> <wavelength_m> <length_m>")) return false;
    std::int64_t seed = 0;
    if (!ParseInt(l.tokens[first], &seed) || seed < 0 || seed > 0xffffffffLL) {
      return Error(l.number, "expected a seed in [0, 4294967295], got '" + Echo(l.tokens[first]) + "'");
    }
    double amp = 0.0;
    double wl = 0.0;
    double len = 0.0;
    if (!Number(l, first + 1, "a rough amplitude in [0, 0.5] m", 0.0, 0.5, false, &amp)) return false;
    if (!Number(l, first + 2, "a rough wavelength in [0.05, 50] m", 0.05 - 1e-12, 50.0, false, &wl)) {
      return false;
    }
    if (!Number(l, first + 3, "a positive rough length", 0.0, kMaxCourseLengthM, true, &len)) return false;
    if (!Extend(l, len)) return false;
    AddRough(static_cast<std::uint32_t>(seed), amp, wl, len);
    return true;
  }

  // Seeded rough ground: per track a sum of sinusoids with wavelengths spread around
  // `wl` and random phases (std::mt19937 with the file's seed), normalised so that the
  // peak amplitude is about `amp`, tapered to zero over one wavelength at both ends so
  // the course stays continuous. Left and right get different phases, so pods roll.
  void AddRough(std::uint32_t seed, double amp, double wl, double len) {
    std::mt19937 rng(seed);
    constexpr int kTerms = 6;
    std::array<std::array<double, 3>, 2 * kTerms> terms{};  // {wavenumber, phase, weight}
    for (auto& t : terms) {
      // Manual uniform mapping: identical on every standard library.
      const double u1 = static_cast<double>(rng()) / 4294967296.0;
      const double u2 = static_cast<double>(rng()) / 4294967296.0;
      t[0] = 2.0 * kPi / (wl * (0.5 + 1.5 * u1));
      t[1] = 2.0 * kPi * u2;
      t[2] = 1.0 / kTerms;
    }
    const double x0 = X();
    const double z0 = Z();
    const double spacing = std::max(0.005, wl / 16.0);
    const int n = std::max(2, static_cast<int>(std::ceil(len / spacing)));
    for (int i = 1; i <= n; ++i) {
      const double u = len * i / n;
      const double taper = std::clamp(std::min(u, len - u) / wl, 0.0, 1.0);
      double zl = 0.0;
      double zr = 0.0;
      for (int k = 0; k < kTerms; ++k) {
        zl += terms[static_cast<std::size_t>(k)][2] *
              std::sin(terms[static_cast<std::size_t>(k)][0] * u + terms[static_cast<std::size_t>(k)][1]);
        const auto& tr = terms[static_cast<std::size_t>(k + kTerms)];
        zr += tr[2] * std::sin(tr[0] * u + tr[1]);
      }
      Add(x0 + u, z0 + amp * taper * zl, z0 + amp * taper * zr);
    }
  }

  std::string_view source_;
  TerrainCourse course_;
  std::string error_;
};

}  // namespace

double TerrainCourse::HeightAt(const std::vector<ProfilePoint>& track, double x_m) {
  if (track.empty()) return 0.0;
  if (x_m <= track.front().x_m) return track.front().z_m;
  if (x_m >= track.back().x_m) return track.back().z_m;
  // First vertex with x > x_m: on a vertical face (equal x) this picks the upper side's
  // later vertex, i.e. the height after the face.
  const auto it = std::upper_bound(track.begin(), track.end(), x_m,
                                   [](double x, const ProfilePoint& p) { return x < p.x_m; });
  const ProfilePoint& b = *it;
  const ProfilePoint& a = *(it - 1);
  const double span = b.x_m - a.x_m;
  if (span <= 0.0) return a.z_m;
  return a.z_m + (b.z_m - a.z_m) * (x_m - a.x_m) / span;
}

double TerrainCourse::LengthM() const { return left.empty() ? 0.0 : left.back().x_m; }

Result<TerrainCourse> ParseTerrain(std::string_view text, std::string_view source_name) {
  try {
    Builder builder(source_name);
    return builder.Run(text);
  } catch (const std::exception& e) {
    // Only std::bad_alloc is possible here, and the course limits above keep a file
    // from asking for it: a resource failure of the machine, hence kInternal (rover-
    // vehicle exits 1 for it, not 2 as for a malformed file; cli::ExitCodeFor).
    return Status(StatusCode::kInternal, std::string(source_name) + ": " + e.what());
  }
}

Result<TerrainCourse> LoadTerrainFile(const std::string& path) {
  ROVER_ASSIGN_OR_RETURN(const std::string text, ReadFile(path));
  return ParseTerrain(text, path);
}

std::vector<std::string> BuiltinCourseNames() {
  return {"flat", "ramp15", "step40", "step30", "stairs", "side", "rough", "drop15", "ramp15down", "sidetip"};
}

std::string BuiltinCourseText(std::string_view name) {
  if (name == "flat") return "name flat\nstart 1.0\nflat 30\n";
  if (name == "ramp15") {
    return "name ramp15\n# 15 deg ramp up to a plateau\nstart 1.0\nflat 2.5\nramp 3.0 15\nflat 10\n";
  }
  if (name == "step40") return "name step40\nstart 1.0\nflat 2.5\nstep 0.40\nflat 10\n";
  if (name == "step30") {
    return "name step30\n# a 0.30 m riser: the front and central pods climb it, the rear pod cannot (eq. "
           "11)\n"
           "start 1.0\nflat 2.5\nstep 0.30\nflat 10\n";
  }
  if (name == "stairs") {
    return "name stairs\n# five steps, 0.17 m rise, 0.28 m tread, landing on top\n"
           "start 1.0\nflat 2.5\nstairs 5 0.17 0.28\nflat 10\n";
  }
  if (name == "side") {
    return "name side\n# left wheels meet a 0.12 m plank, later the right wheels a 0.10 m dip\n"
           "start 1.0\nflat 2.5\nside left 0.12 2.0 0.3\nflat 1.0\nside right -0.10 2.0 0.3\nflat 10\n";
  }
  if (name == "rough") return "name rough\nstart 1.0\nflat 2.0\nrough 7 0.05 0.8 12\nflat 10\n";
  if (name == "drop15") return "name drop15\n# down a 0.15 m drop\nstart 1.0\nflat 2.5\ndrop 0.15\nflat 10\n";
  if (name == "ramp15down") {
    return "name ramp15down\n# 15 deg ramp down to a lower level\nstart 1.0\nflat 2.5\nramp 3.0 -15\nflat "
           "10\n";
  }
  if (name == "sidetip") {
    return "name sidetip\n# a side slope near tipping: the left track rises 0.39 m (40 deg of roll) over 1.5 "
           "m, "
           "holds 1 m, falls back\nstart 1.0\nflat 2.5\nside left 0.39 4.0 1.5\nflat 10\n";
  }
  return {};
}

Result<TerrainCourse> BuiltinCourse(std::string_view name) {
  const std::string text = BuiltinCourseText(name);
  if (text.empty()) return Status(StatusCode::kNotFound, "unknown built-in course '" + Echo(name) + "'");
  return ParseTerrain(text, std::string("<builtin:") + std::string(name) + ">");
}

}  // namespace rover::sim
