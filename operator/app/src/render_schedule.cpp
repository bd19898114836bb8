#include "rover/operator/render_schedule.hpp"

#include <algorithm>
#include <climits>

#include "rover/common/format.hpp"

namespace rover::op {
namespace {
int64_t PeriodNs(double rate_or_period, bool is_rate) {
  if (!(rate_or_period > 0.0)) return 0;
  const double period_s = is_rate ? 1.0 / rate_or_period : rate_or_period;
  return std::max<int64_t>(1, static_cast<int64_t>(period_s * 1e9));
}
}  // namespace

bool RenderSchedule::Stream::Take(int64_t now_ns) {
  if (period_ns == 0 || now_ns < next_ns) return false;
  next_ns += period_ns;
  if (next_ns <= now_ns) next_ns = now_ns + period_ns;  // late: skip, do not burst
  return true;
}

RenderSchedule::RenderSchedule(int64_t start_mono_ns, double snapshot_period_s, double video_fps,
                               double frames_hz) {
  snapshot_.period_ns = PeriodNs(snapshot_period_s, false);
  snapshot_.next_ns = start_mono_ns + snapshot_.period_ns;
  video_.period_ns = PeriodNs(video_fps, true);
  video_.next_ns = start_mono_ns;
  frame_.period_ns = PeriodNs(frames_hz, true);
  frame_.next_ns = start_mono_ns;
}

RenderDue RenderSchedule::Poll(int64_t now_mono_ns) {
  RenderDue due;
  due.snapshot = snapshot_.Take(now_mono_ns);
  due.video = video_.Take(now_mono_ns);
  due.frame = frame_.Take(now_mono_ns);
  return due;
}

int64_t RenderSchedule::NextDueNs() const {
  int64_t next = INT64_MAX;
  for (const Stream* s : {&snapshot_, &video_, &frame_}) {
    if (s->period_ns != 0) next = std::min(next, s->next_ns);
  }
  return next;
}

std::string DescribeSegment(const input::Mission& mission, std::size_t index) {
  if (index >= mission.segments.size()) return "mission finished";
  const auto& s = mission.segments[index];
  std::string what;
  switch (s.kind) {
    case input::SegmentKind::kHold: what = "hold (stop)"; break;
    case input::SegmentKind::kEstop: what = "engage e-stop"; break;
    case input::SegmentKind::kClearEstop: what = "clear e-stop"; break;
    case input::SegmentKind::kDrive: {
      const auto& t = s.twist;
      what = "drive";
      auto add = [&](const char* key, double v, const char* unit) {
        if (v != 0.0) what += fmt::format(" {}={:.2f} {}", key, v, unit);
      };
      add("vx", t[model::kVx], "m/s");
      add("vy", t[model::kVy], "m/s");
      add("vz", t[model::kVz], "m/s");
      add("wx", t[model::kWx], "rad/s");
      add("wy", t[model::kWy], "rad/s");
      add("wz", t[model::kWz], "rad/s");
      if (t.isExactlyZero()) what += " (zero twist)";
      break;
    }
  }
  return fmt::format("segment {}/{} (line {}): {} for {:.1f} s", index + 1, mission.segments.size(),
                     s.source_line, what, s.duration_s);
}

}  // namespace rover::op
