#pragma once
// Mission scripts: timed segments of body twists (operator/input/MISSION.md).
//
// Format, one segment per line; '#' starts a comment; blank lines are ignored:
//
//   <duration_s> [vx=<m/s>] [vy=<m/s>] [vz=<m/s>] [wx=<rad/s>] [wy=<rad/s>] [wz=<rad/s>]
//       drive with that body twist V_WB_B (unnamed components are 0) for duration_s
//   <duration_s> hold         enable = false (vehicle stops) for duration_s
//   <duration_s> estop        engage the e-stop at the segment start, then hold
//   <duration_s> clear_estop  clear the e-stop at the segment start, then hold
//
// duration_s is a finite decimal number >= 0 (seconds). Keys are lower case, no
// spaces around '='; each key at most once per line. A segment with no keys
// drives with a zero twist (enable = true). The mission ends after the last
// segment; the player then reports finished and a disabled zero command.
//
// Example:
//   # climb the step
//   1.0 hold
//   4.0 vx=0.3
//   2.0 vx=0.2 wz=0.1   # gentle turn
//   0.5 estop
//   0.5 clear_estop
//   2.0 vx=-0.2
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rover/common/status.hpp"
#include "rover/input/command.hpp"

namespace rover::input {

enum class SegmentKind { kDrive, kHold, kEstop, kClearEstop };

struct MissionSegment {
  SegmentKind kind = SegmentKind::kDrive;
  double duration_s = 0.0;
  model::Twist twist;   ///< kDrive only; zero otherwise
  int source_line = 0;  ///< 1-based line in the script, for messages
};

struct Mission {
  std::vector<MissionSegment> segments;
  [[nodiscard]] double TotalDurationS() const;
};

/// Limits a script must respect; anything outside is an error, not a clamp,
/// so a typo (vx=30) is caught before the rover moves.
struct MissionParseOptions {
  double max_duration_s = 24.0 * 3600.0;
  double max_abs_linear_mps = 5.0;
  double max_abs_angular_radps = 5.0;
  std::size_t max_errors = 50;  ///< stop collecting after this many
};

/// Parses a whole script. Never throws, accepts any bytes (CRLF, tabs, NUL).
/// A bad script is kParseError naming every bad line (up to options.max_errors), in
/// script order, one per line of the message: "line 3: unknown key 'vq' ..." (a
/// whole-script error such as "mission has no segments" has no line prefix).
[[nodiscard]] Result<Mission> ParseMission(std::string_view text, const MissionParseOptions& options = {});

/// What the player wants published at one instant.
struct MissionOutput {
  Command command;
  /// E-stop requests of every estop/clear_estop segment whose start was
  /// crossed since the previous Update() (in script order; usually empty).
  std::vector<EstopAction> estop_actions;
  std::optional<std::size_t> segment_index;  ///< empty before start / after the end
  bool finished = false;
};

/// Maps elapsed mission time to the current command. Time is given by the
/// caller (monotonic seconds since the mission started), so it is testable.
class MissionPlayer {
 public:
  explicit MissionPlayer(Mission mission);

  /// Stateless query: the command and segment at elapsed_s (no e-stop events).
  [[nodiscard]] MissionOutput At(double elapsed_s) const;
  /// Like At(), plus the e-stop actions crossed in (previous elapsed, elapsed_s].
  /// A zero-duration estop segment is therefore never missed. Time going
  /// backwards reports no actions.
  [[nodiscard]] MissionOutput Update(double elapsed_s);

  [[nodiscard]] double TotalDurationS() const { return total_s_; }
  [[nodiscard]] bool Finished(double elapsed_s) const { return elapsed_s >= total_s_; }
  [[nodiscard]] const Mission& mission() const { return mission_; }

 private:
  Mission mission_;
  std::vector<double> start_s_;  ///< start time of each segment
  double total_s_ = 0.0;
  double last_update_s_ = -1.0;  ///< < 0: nothing crossed yet
  std::size_t next_event_ = 0;   ///< first segment whose start is not yet reported
};

}  // namespace rover::input
