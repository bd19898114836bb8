// The traction index panel: sigma_c gauge, sigma, climb margin and the timeline.
#include "frame.hpp"

namespace rover::dashboard {

void DashboardRenderer::Frame::SigmaPanel() {
  const cv::Rect& r = layout_.sigma_panel;
  PanelFrame(r, "traction index (paper eq. 12)");
  // Gauge: sigma_c on its fixed range [0, 1.5] (three unit directions in 2-D).
  const int gx = r.x + 12;
  const int gy = r.y + 50;
  const int gw = 230;
  const double sc = s_.has_state ? s_.sigma_c : kNoData;
  Text("sigma_c (contact directions)", {gx, gy - 14}, 0.42, kDim);
  rs_.FillRect(cv::Rect(gx, gy, gw, 22), cv::Scalar(60, 60, 60));
  if (Ok(sc)) {
    const double f = std::clamp(sc / 1.5, 0.0, 1.0);
    const cv::Scalar col = sc < 0.2 ? kBad : sc < 0.5 ? kWarn : kGood;
    rs_.FillRect(cv::Rect(gx, gy, static_cast<int>(std::lround(f * gw)), 22), col);
  }
  rs_.StrokeRect(cv::Rect(gx, gy, gw, 22), kBorder);
  for (int k = 0; k <= 3; ++k) {
    const int x = gx + k * gw / 3;
    rs_.FillRect(cv::Point(x, gy + 22), cv::Point(x, gy + 28), kDim);
    Text(TextBuf().Fixed(0.5 * k, 1), {x - 8, gy + 42}, 0.35, kDim);
  }
  Value("sigma_c", sc, 3, "", {gx + gw + 8, gy + 17}, 0.5);
  Text("sigma (physical)", {gx, gy + 62}, 0.42, kDim);
  const double sg = s_.has_state ? s_.sigma : kNoData;
  if (Ok(sg)) {
    TextBuf t;
    t.Sci(sg) << " " << o_.sigma_unit;
    Text(t, {gx, gy + 84}, 0.55, kSigma, 1);
  } else {
    MarkNoData("sigma");
    Text("no data", {gx, gy + 84}, 0.55, kNoDataColor);
  }
  Text("climb margin (>= 1 climbable)", {gx, gy + 106}, 0.42, kDim);
  const double cm = s_.has_state ? s_.climb_margin : kNoData;
  const double step = s_.has_state ? s_.climb_step_height_m : kNoData;
  if (Ok(cm)) {
    TextBuf t;
    t.Fixed(cm, 2);
    if (Ok(step)) {
      t << "  (step ";
      t.Fixed(step, 2) << " m)";
    }
    Text(t, {gx, gy + 128}, 0.5, cm >= 1.0 ? kGood : kBad);
  } else {
    MarkNoData("climb_margin");
    Text("no data", {gx, gy + 128}, 0.5, kNoDataColor);
  }
  Timeline({r.x + 330, r.y + 30, r.width - 390, r.height - 68});
}

void DashboardRenderer::Frame::Timeline(const cv::Rect& plot) {
  rs_.FillRect(plot, cv::Scalar(28, 28, 28));
  rs_.StrokeRect(plot, kBorder);
  const double window = Ok(o_.timeline_window_s) ? std::clamp(o_.timeline_window_s, 1.0, 3600.0) : 20.0;
  const History* h = in_.history;
  // Right axis range for sigma: nice ceiling of the window's maximum.
  double sigma_max = 0.0;
  double t_now = kNoData;
  if (h != nullptr && !h->empty()) t_now = h->back().t_s;
  const bool have = h != nullptr && !h->empty() && Ok(t_now);
  if (have) {
    for (std::size_t i = 0; i < h->size(); ++i) {
      const HistorySample& s = (*h)[i];
      if (Ok(s.t_s) && t_now - s.t_s <= window && Ok(s.sigma)) sigma_max = std::max(sigma_max, s.sigma);
    }
  }
  const double sigma_full = NiceCeil3(sigma_max > 0.0 ? sigma_max : 1.5);
  // Grid, time ticks every 5 s, left axis sigma_c 0..1.5, right axis sigma.
  for (int k = 0; k <= 3; ++k) {
    const int y = plot.y + plot.height - k * plot.height / 3;
    rs_.FillRect(cv::Point(plot.x, y), cv::Point(plot.x + plot.width, y), cv::Scalar(50, 50, 50));
    Text(TextBuf().Fixed(0.5 * k, 1), {plot.x - 28, y + 4}, 0.35, kSigmaC);
    Text(TextBuf().Sci(sigma_full * k / 3.0), {plot.x + plot.width + 4, y + 4}, 0.35, kSigma);
  }
  const double t_step = NiceCeil(window / 6.0);  // at most ~6 time ticks
  for (int k = 0; k <= 12; ++k) {
    const double t = k * t_step;
    if (t > window + 1e-9) break;
    const int x = plot.x + plot.width - static_cast<int>(std::lround(t / window * plot.width));
    rs_.FillRect(cv::Point(x, plot.y + plot.height), cv::Point(x, plot.y + plot.height + 5), kDim);
    Text(t == 0.0 ? TextBuf("0") : TextBuf().Fixed(-t, 0), {x - 8, plot.y + plot.height + 18}, 0.35, kDim);
  }
  Text("t - now [s]", {plot.x + plot.width / 2 - 35, plot.y + plot.height + 32}, 0.38, kDim);
  Text("sigma_c [-] (left)", {plot.x, plot.y - 6}, 0.38, kSigmaC);
  Text(TextBuf() << "sigma [" << o_.sigma_unit << "] (right)", {plot.x + plot.width - 150, plot.y - 6}, 0.38,
       kSigma);
  if (!have) {
    MarkNoData("history");
    Text("no data", {plot.x + plot.width / 2 - 40, plot.y + plot.height / 2 + 8}, 0.7, kNoDataColor, 2);
    return;
  }
  auto x_of = [&](double t) { return plot.x + plot.width - (t_now - t) / window * plot.width; };
  auto plot_series = [&](auto value_of, double full, const cv::Scalar& color) {
    std::vector<cv::Point>& run = scratch_.series_px;  // reused: reserved to the history's size
    run.clear();
    auto flush = [&] {
      if (run.size() >= 2) rs_.Polyline(run.data(), static_cast<int>(run.size()), false, 1.0, color);
      if (run.size() == 1) rs_.Disc(run[0], 1.0, color, false);
      run.clear();
    };
    for (std::size_t i = 0; i < h->size(); ++i) {
      const HistorySample& s = (*h)[i];
      const double v = value_of(s);
      if (!Ok(s.t_s) || t_now - s.t_s > window || s.t_s > t_now || !Ok(v)) {
        flush();  // gaps for missing samples, never a line through "no data"
        continue;
      }
      const double f = std::clamp(v / full, 0.0, 1.0);
      run.push_back(Pt(x_of(s.t_s), plot.y + plot.height - f * plot.height));
    }
    flush();
  };
  plot_series([](const HistorySample& s) { return s.sigma_c; }, 1.5, kSigmaC);
  plot_series([](const HistorySample& s) { return s.sigma; }, sigma_full, kSigma);
}

}  // namespace rover::dashboard
