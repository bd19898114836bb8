// The banner: mode (colored), its detail, vehicle id, seq and UTC clock.
#include "frame.hpp"
#include "rover/dashboard/snapshot.hpp"

namespace rover::dashboard {

void DashboardRenderer::Frame::Banner() {
  const Mode mode = s_.has_state ? s_.mode : Mode::kNoState;
  const cv::Rect& r = layout_.banner;
  const cv::Scalar bg = ModeColor(mode);
  rs_.FillRect(r, bg);
  const cv::Scalar fg = mode == Mode::kEstop ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0);
  Text(ModeName(mode), {16, 36}, 1.0, fg, 2);
  TextBuf detail;
  if (!s_.has_state) {
    MarkNoData("state");
    detail << "no vehicle state received";
  } else {
    detail << s_.mode_detail;
    if (s_.estop_latched && mode != Mode::kEstop) detail << "  [e-stop latched]";
    if (s_.confidence.estimate_uncertain) detail << "  [uncertain estimate]";
  }
  if (Ok(in_.link.state_age_s) && in_.link.state_age_s > 1.0) {
    detail << "  STATE STALE ";
    detail.Fixed(in_.link.state_age_s, 1) << " s";
  }
  detail.Ellipsize(60, 57);
  Text(detail, {400, 32}, 0.55, fg, 1);
  TextBuf right;
  if (!s_.vehicle_id.empty()) right << s_.vehicle_id << "  ";
  if (s_.has_state) {
    right << "seq ";
    right.Int(s_.seq) << "  ";
  }
  if (in_.wall_ns != 0) {
    char utc[32];
    const std::string_view t(utc, FormatUtcBasic(in_.wall_ns, utc, sizeof utc));
    // 20261213T161500.123Z -> 16:15:00.1 UTC
    if (t.size() >= 17) {
      right << t.substr(9, 2) << ":" << t.substr(11, 2) << ":" << t.substr(13, 4) << " UTC";
    }
  }
  Text(right, {kWidth - glyphs_.Width(right, 0.5, 1) - 12, 32}, 0.5, fg, 1);
}

}  // namespace rover::dashboard
