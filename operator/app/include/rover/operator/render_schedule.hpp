#pragma once
// When the dashboard must be rendered: a render is expensive next to a command
// period (docs/BENCHMARKS.md "Dashboard renderer"), so the app
// renders only for a periodic snapshot, a video frame or a published JPEG
// frame (plus SIGUSR1 and exit, which the app requests itself), never per
// command period. Pure: times are given by the caller.
#include <cstdint>
#include <string>

#include "rover/input/mission.hpp"

namespace rover::op {

struct RenderDue {
  bool snapshot = false;  ///< periodic PNG
  bool video = false;     ///< one video frame
  bool frame = false;     ///< one JPEG on rt/rover/dashboard/compressed
  [[nodiscard]] bool any() const { return snapshot || video || frame; }
};

class RenderSchedule {
 public:
  /// Periods from rates; 0 turns a stream off. The first snapshot is due one
  /// period after start (the start has nothing to show yet); video and frames
  /// are due at once.
  RenderSchedule(int64_t start_mono_ns, double snapshot_period_s, double video_fps, double frames_hz);
  /// What is due at now; each due stream advances to its next deadline (a late
  /// poll yields one render, not a burst).
  RenderDue Poll(int64_t now_mono_ns);
  /// The earliest deadline of any enabled stream; INT64_MAX when all are off.
  [[nodiscard]] int64_t NextDueNs() const;

 private:
  struct Stream {
    int64_t period_ns = 0;  ///< 0 = off
    int64_t next_ns = 0;
    bool Take(int64_t now_ns);
  };
  Stream snapshot_, video_, frame_;
};

/// "segment 2/5 (line 4): drive vx=0.30 m/s wz=0.10 rad/s for 4.0 s" for logs.
[[nodiscard]] std::string DescribeSegment(const input::Mission& mission, std::size_t index);

}  // namespace rover::op
