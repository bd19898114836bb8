// The wheel rates panel: command outline and measured bar per wheel, limits.
#include "frame.hpp"

namespace rover::dashboard {

void DashboardRenderer::Frame::WheelPanel() {
  const cv::Rect& r = layout_.wheel_panel;
  const double limit = d_.wheel_rate_limit_radps;
  const bool has_limit = Ok(limit) && limit > 0.0;
  PanelFrame(r, "wheel rates [rad/s]  (red: limit)");
  if (!s_.has_state) {
    NoDataPanel(r, "wheel_rates");
    return;
  }
  double full = has_limit ? limit * 1.1 : 0.0;
  if (!has_limit) {
    MarkNoData("wheel_rate_limit");
    for (std::size_t i = 0; i < 6; ++i) {
      for (double v : {s_.wheel_rate_command_radps[i], s_.wheel_rate_measured_radps[i]}) {
        if (Ok(v)) full = std::max(full, std::abs(v));
      }
    }
    full = NiceCeil(std::max(full, 1.0));
  }
  const int bx = r.x + 46;
  const int bw = 300;
  const int cxb = bx + bw / 2;
  static constexpr const char* kNames[6] = {"FR", "FL", "CR", "CL", "RR", "RL"};
  static constexpr const char* kCmdLabels[6] = {"wheel_rate_command[0]", "wheel_rate_command[1]",
                                                "wheel_rate_command[2]", "wheel_rate_command[3]",
                                                "wheel_rate_command[4]", "wheel_rate_command[5]"};
  static constexpr const char* kMeasLabels[6] = {"wheel_rate_measured[0]", "wheel_rate_measured[1]",
                                                 "wheel_rate_measured[2]", "wheel_rate_measured[3]",
                                                 "wheel_rate_measured[4]", "wheel_rate_measured[5]"};
  auto x_of = [&](double v) {
    return cxb + static_cast<int>(std::lround(std::clamp(v / full, -1.0, 1.0) * bw / 2));
  };
  const int top = r.y + 30;
  const int row_h = 21;
  for (std::size_t i = 0; i < 6; ++i) {
    const int y = top + static_cast<int>(i) * row_h;
    Text(kNames[i], {r.x + 10, y + 14}, 0.42, kText);
    rs_.FillRect(cv::Rect(bx, y, bw, row_h - 4), cv::Scalar(28, 28, 28));
    const double cmd = s_.wheel_rate_command_radps[i];
    const double meas = s_.wheel_rate_measured_radps[i];
    if (Ok(meas)) {
      const int xm = x_of(meas);
      rs_.FillRect(cv::Point(std::min(cxb, xm), y + 3), cv::Point(std::max(cxb, xm), y + row_h - 7),
                   has_limit && std::abs(meas) > limit ? kBad : kMeas);
    }
    if (Ok(cmd)) {
      const int xc = x_of(cmd);
      rs_.StrokeRect(cv::Point(std::min(cxb, xc), y + 1), cv::Point(std::max(cxb, xc), y + row_h - 5), kCmd);
    }
    Value(kCmdLabels[i], cmd, 2, "", {bx + bw + 10, y + 14}, 0.4, kCmd, true);
    Value(kMeasLabels[i], meas, 2, "", {bx + bw + 80, y + 14}, 0.4, kMeas, true);
  }
  const int bottom = top + 6 * row_h - 4;
  rs_.FillRect(cv::Point(cxb, top - 2), cv::Point(cxb, bottom + 2), kDim);
  if (has_limit) {
    for (double v : {-limit, limit}) {
      const int x = x_of(v);
      rs_.Line(cv::Point2d(x, top - 4), cv::Point2d(x, bottom + 4), 2.0, kBad, false);
    }
    Text(TextBuf().Signed(-limit, 1), {x_of(-limit) - 18, bottom + 18}, 0.36, kBad);
    Text(TextBuf().Signed(limit, 1), {x_of(limit) - 18, bottom + 18}, 0.36, kBad);
    Text("outline = command, bar = measured", {cxb - 110, bottom + 18}, 0.36, kDim);
  } else {
    Text(TextBuf("limit: no data (scale ").Signed(full, 1) << ")", {bx, bottom + 18}, 0.36, kNoDataColor);
  }
  Text("cmd", {bx + bw + 16, r.y + 18}, 0.4, kCmd);
  Text("meas", {bx + bw + 84, r.y + 18}, 0.4, kMeas);
}

}  // namespace rover::dashboard
