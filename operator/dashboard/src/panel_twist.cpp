// The body twist panel: commanded, limited and measured V_WB_B with bars.
#include "frame.hpp"

namespace rover::dashboard {
namespace {
constexpr int kHeaderBaseline = 40;  ///< the cmd / limited / measured legend
constexpr int kFirstRowBaseline = 62;
constexpr int kRowPitch = 28;
constexpr int kValueColumn = 100;  ///< first value column, from the text inset
constexpr int kValuePitch = 70;    ///< between the cmd, limited and measured columns
constexpr int kBarX = 306;         ///< bar area, from the panel's left edge
constexpr int kBarWidth = 130;
}  // namespace

void DashboardRenderer::Frame::TwistPanel() {
  const cv::Rect& r = layout_.twist_panel;
  PanelFrame(r, "body twist V_WB_B");
  const int x0 = r.x + layout::kTitleInsetX;
  Text("cmd", {x0 + kValueColumn, r.y + kHeaderBaseline}, 0.42, kCmd);
  Text("limited", {x0 + kValueColumn + 60, r.y + kHeaderBaseline}, 0.42, kLim);
  Text("measured", {x0 + kValueColumn + 132, r.y + kHeaderBaseline}, 0.42, kMeas);
  if (!s_.has_state) {
    NoDataPanel(r, "twist");
    return;
  }
  struct Row {
    const char* name;
    const char* unit;
    model::TwistAxis axis;
    double limit;
  };
  const double lin_x = d_.max_linear_mps[0];
  const double lin_z = d_.max_linear_mps[2];
  const double ang_y = d_.max_angular_radps[1];
  const double ang_z = d_.max_angular_radps[2];
  const Row rows[4] = {{"vx", "m/s", model::kVx, lin_x},
                       {"vz", "m/s", model::kVz, lin_z},
                       {"wy", "rad/s", model::kWy, ang_y},
                       {"wz", "rad/s", model::kWz, ang_z}};
  const int bar_x = r.x + kBarX;
  const int bar_w = kBarWidth;
  for (int i = 0; i < 4; ++i) {
    const Row& row = rows[i];
    const int y = r.y + kFirstRowBaseline + i * kRowPitch;
    Text(TextBuf() << row.name << " [" << row.unit << "]", {x0, y}, 0.45, kText);
    const double v[3] = {s_.commanded[row.axis], s_.limited[row.axis], s_.measured[row.axis]};
    const cv::Scalar col[3] = {kCmd, kLim, kMeas};
    static constexpr const char* kLabels[4][3] = {{"commanded.vx", "limited.vx", "measured.vx"},
                                                  {"commanded.vz", "limited.vz", "measured.vz"},
                                                  {"commanded.wy", "limited.wy", "measured.wy"},
                                                  {"commanded.wz", "limited.wz", "measured.wz"}};
    double full = Ok(row.limit) && row.limit > 0.0 ? row.limit : 0.0;
    if (full == 0.0) {
      for (double x : v) full = std::max(full, Ok(x) ? std::abs(x) : 0.0);
      full = NiceCeil(std::max(full, 0.1));
    }
    const int cxb = bar_x + bar_w / 2;
    rs_.FillRect(cv::Rect(bar_x, y - 14, bar_w, 20), cv::Scalar(28, 28, 28));
    rs_.FillRect(cv::Point(cxb, y - 16), cv::Point(cxb, y + 8), kDim);
    for (int k = 0; k < 3; ++k) {
      Value(kLabels[i][k], v[k], 3, "", {x0 + kValueColumn + k * kValuePitch, y}, 0.42, col[k], true);
      if (!Ok(v[k])) continue;
      const double f = std::clamp(v[k] / full, -1.0, 1.0);
      const int len = static_cast<int>(std::lround(f * bar_w / 2));
      const int yy = y - 12 + k * 6;
      rs_.FillRect(cv::Point(std::min(cxb, cxb + len), yy), cv::Point(std::max(cxb, cxb + len), yy + 4),
                   col[k]);
    }
    Text(TextBuf("+/-").Fixed(full, full < 1.0 ? 2 : 1), {bar_x + bar_w + 6, y}, 0.36, kDim);
  }
  const int y = r.y + r.height - 10;
  Text("saturation", {x0, y}, 0.42, kDim);
  Value("saturation_scale", s_.saturation_scale, 2, "", {x0 + 85, y}, 0.42,
        Ok(s_.saturation_scale) && s_.saturation_scale < 1.0 ? kWarn : kText);
  Text("slip residual", {x0 + 160, y}, 0.42, kDim);
  Value("slip_residual", s_.slip_residual_mps, 3, "m/s", {x0 + 270, y}, 0.42);
  if (!Ok(lin_x)) Text("(bar scale: auto)", {x0 + 380, y}, 0.35, kDim);
}

}  // namespace rover::dashboard
