// The strip "ahead of the rover": the vehicle's margin prediction (rt/rover/prediction)
// along the central axle's next 1.5 m of travel. The tip-over stability as a curve over
// its warn / critical bands, sigma_c thin behind it, the ground nobody traced greyed,
// which pods stand on traced ground, the risers with their height and climb margin, and
// the vehicle's warning line in its level's colour.
#include "frame.hpp"

namespace rover::dashboard {
namespace {
constexpr double kHorizonM = 1.5;         ///< the predictor's horizon: the axis' default span
constexpr double kMaxHorizonM = 5.0;      ///< a longer prediction is drawn up to this
constexpr double kHalfStepM = 0.025;      ///< half the sample spacing: a sample's column
constexpr double kSigmaCFullScale = 1.5;  ///< sigma_c's range (three unit directions in 2-D)
constexpr int kWarningBoxX = 150;         ///< from the panel's left edge, right of the title
constexpr int kPlotLeft = 44;             ///< plot from the panel's left edge (room for the labels)
constexpr int kSummaryWidth = 150;        ///< the numbers right of the plot
constexpr int kPlotTop = 34;              ///< below the warning line
constexpr int kPlotHeight = 56;
constexpr int kTrackRowPx = 4;  ///< one row per pod under the plot (3 px bar + 1 px gap)
constexpr std::size_t kMaxWarningChars = 64;
inline const cv::Scalar kBandOk{34, 44, 34};
inline const cv::Scalar kBandWarn{20, 52, 70};
inline const cv::Scalar kBandCritical{30, 30, 72};
inline const cv::Scalar kUntracedColumn{58, 58, 58};
inline const cv::Scalar kTrackKnown{70, 140, 70};
inline const cv::Scalar kTrackUnknown{70, 70, 70};

cv::Scalar StabilityColor(double stability, const PredictionView& p) {
  if (!Ok(stability)) return colors::kPredictionUnknown;
  if (Ok(p.stability_critical) && stability < p.stability_critical) return colors::kPredictionCritical;
  if (Ok(p.stability_warn) && stability < p.stability_warn) return colors::kPredictionWarn;
  return colors::kPredictionOk;
}

const char* PodName(int pod) { return pod == 0 ? "central" : pod == 2 ? "rear" : "front"; }

}  // namespace

void DashboardRenderer::Frame::PredictionPanel() {
  const cv::Rect& r = layout_.prediction_panel;
  const PredictionView& p = in_.prediction;
  PanelFrame(r, "stability ahead");
  const cv::Rect plot(r.x + kPlotLeft, r.y + kPlotTop, r.width - kPlotLeft - kSummaryWidth, kPlotHeight);
  layout_.prediction_plot = plot;
  layout_.prediction_stale = p.has_prediction && Ok(p.age_s) && p.age_s > kPredictionStaleS;
  PredictionWarning(cv::Rect(r.x + kWarningBoxX, r.y + 4, r.width - kWarningBoxX - 6, 22));
  double horizon = kHorizonM;
  if (p.valid && p.n_samples > 0) {
    const double last = p.samples[std::min(p.n_samples, kMaxPredictedSamples) - 1].distance_m;
    if (Ok(last)) horizon = std::clamp(last, kHorizonM, kMaxHorizonM);
  }
  PredictionAxes(plot, horizon);
  if (!p.has_prediction || !p.valid) {
    MarkNoData("prediction");
    const std::string_view what = p.has_prediction ? "prediction not valid" : "no prediction";
    Text(what, {plot.x + plot.width / 2 - glyphs_.Width(what, 0.55, 1) / 2, plot.y + plot.height / 2 + 6},
         0.55, kNoDataColor);
    return;
  }
  PredictionCurve(plot, horizon);
  PredictionRisers(plot, horizon);
  PredictionSummary(plot.x + plot.width + 10, r.y + kPlotTop + 8);
}

/// The warning line: the vehicle's text in a box of its level's colour, or what is
/// missing (no prediction, not valid and why, stale and how old).
void DashboardRenderer::Frame::PredictionWarning(const cv::Rect& box) {
  const PredictionView& p = in_.prediction;
  const cv::Point at(box.x + 6, box.y + box.height - 6);
  if (!p.has_prediction) {
    Text("no prediction received", at, 0.5, kNoDataColor);
    return;
  }
  if (layout_.prediction_stale) {
    layout_.prediction_warning = box;
    rs_.FillRect(box, colors::kPredictionUnknown);
    TextBuf t("PREDICTION STALE ");
    t.Fixed(p.age_s, 1) << " s";
    if (!p.warning.empty()) t << "  (was: " << p.warning << ")";
    t.Ellipsize(kMaxWarningChars, kMaxWarningChars - 3);
    Text(t, at, 0.5, cv::Scalar(0, 0, 0));
    return;
  }
  if (!p.valid) {
    TextBuf t("no prediction: ");
    t << (p.reason.empty() ? std::string_view("no reason given") : std::string_view(p.reason));
    t.Ellipsize(kMaxWarningChars, kMaxWarningChars - 3);
    Text(t, at, 0.5, kNoDataColor);
    return;
  }
  if (p.warning_level <= 0 || p.warning.empty()) {
    Text("no warning", at, 0.5, kDim);
    return;
  }
  const bool critical = p.warning_level >= 2;
  layout_.prediction_warning = box;
  rs_.FillRect(box, critical ? colors::kPredictionCritical : colors::kPredictionWarn);
  TextBuf t(p.warning);
  t.Ellipsize(kMaxWarningChars, kMaxWarningChars - 3);
  Text(t, at, 0.5, critical ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0));
}

/// Bands of the stability axis (critical, warn, ok), the distance grid and labels.
void DashboardRenderer::Frame::PredictionAxes(const cv::Rect& plot, double horizon_m) {
  auto y_of = [&](double v) {
    return plot.y + plot.height - static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * plot.height));
  };
  // The bands at the vehicle's own thresholds (in its prediction); none before one came.
  const PredictionView& p = in_.prediction;
  const bool bands = Ok(p.stability_warn) && Ok(p.stability_critical);
  const double warn = bands ? p.stability_warn : 0.0;
  const double critical = bands ? std::min(p.stability_critical, warn) : 0.0;
  rs_.FillRect(cv::Point(plot.x, y_of(1.0)), cv::Point(plot.x + plot.width - 1, y_of(warn)), kBandOk);
  if (bands) {
    rs_.FillRect(cv::Point(plot.x, y_of(warn)), cv::Point(plot.x + plot.width - 1, y_of(critical)),
                 kBandWarn);
    rs_.FillRect(cv::Point(plot.x, y_of(critical)), cv::Point(plot.x + plot.width - 1, y_of(0.0) - 1),
                 kBandCritical);
  }
  rs_.StrokeRect(plot, kBorder);
  Text("1", {plot.x - 14, y_of(1.0) + 8}, 0.35, kDim);
  if (bands) {
    for (const double v : {warn, critical}) {
      TextBuf t;
      t.Fixed(v, 2);
      Text(t, {plot.x - 34, y_of(v) + 4}, 0.35, kDim);
    }
  }
  const int bottom = plot.y + plot.height + 3 * kTrackRowPx + 2;
  Text("pods", {plot.x - 36, bottom}, 0.35, kDim);
  for (int k = 0; k <= 20; ++k) {
    const double d = 0.25 * k;
    if (d > horizon_m + 1e-9) break;
    const int x = plot.x + static_cast<int>(std::lround(d / horizon_m * (plot.width - 1)));
    rs_.FillRect(cv::Point(x, plot.y + 1), cv::Point(x, plot.y + plot.height - 1), cv::Scalar(62, 62, 62));
    if (k % 2 == 0) {
      TextBuf t;
      t.Fixed(d, 1);
      if (d + 0.5 > horizon_m + 1e-9) t << " m";
      Text(t, {x - 8, bottom + 13}, 0.35, kDim);
    }
  }
}

/// Untraced columns, the per-pod "traced" tracks, sigma_c, the stability curve by band
/// and a tick where the command would need more than the wheel rate limit.
void DashboardRenderer::Frame::PredictionCurve(const cv::Rect& plot, double horizon_m) {
  const PredictionView& p = in_.prediction;
  const std::size_t n = std::min(p.n_samples, kMaxPredictedSamples);
  auto x_of = [&](double d) { return plot.x + std::clamp(d / horizon_m, 0.0, 1.0) * (plot.width - 1); };
  auto y_of = [&](double v, double full) {
    return plot.y + plot.height - 1 - std::clamp(v / full, 0.0, 1.0) * (plot.height - 2);
  };
  const int track_y = plot.y + plot.height + 1;
  for (std::size_t k = 0; k < n; ++k) {
    const PredictedSampleView& s = p.samples[k];
    if (!Ok(s.distance_m)) continue;
    const int x0 = static_cast<int>(std::lround(x_of(s.distance_m - kHalfStepM)));
    const int x1 = std::max(x0, static_cast<int>(std::lround(x_of(s.distance_m + kHalfStepM))) - 1);
    if (!s.placed || !s.known[1]) {
      rs_.FillRect(cv::Point(x0, plot.y + 1), cv::Point(x1, plot.y + plot.height - 2), kUntracedColumn);
    }
    for (int pod = 0; pod < 3; ++pod) {  // [front, central, rear], top to bottom
      const int y = track_y + pod * kTrackRowPx;
      rs_.FillRect(cv::Point(x0, y), cv::Point(x1, y + kTrackRowPx - 2),
                   s.known[static_cast<std::size_t>(pod)] ? kTrackKnown : kTrackUnknown);
    }
    if (s.saturates) {
      rs_.FillRect(cv::Point(x0, plot.y + 1), cv::Point(x1, plot.y + 4), colors::kPredictionCritical);
    }
  }
  for (std::size_t k = 0; k + 1 < n; ++k) {  // sigma_c behind the stability
    const PredictedSampleView& a = p.samples[k];
    const PredictedSampleView& b = p.samples[k + 1];
    if (!a.placed || !b.placed || !Ok(a.sigma_c) || !Ok(b.sigma_c) || !Ok(a.distance_m) || !Ok(b.distance_m))
      continue;
    rs_.Line({x_of(a.distance_m), y_of(a.sigma_c, kSigmaCFullScale)},
             {x_of(b.distance_m), y_of(b.sigma_c, kSigmaCFullScale)}, 1.0, kSigmaC);
  }
  // The curve keeps its band's colour on untraced ground too (the column behind it
  // says the ground is extrapolated): a low margin ahead must not turn grey.
  for (std::size_t k = 0; k < n; ++k) {
    const PredictedSampleView& a = p.samples[k];
    if (!a.placed || !Ok(a.stability) || !Ok(a.distance_m)) continue;
    const cv::Point2d pa(x_of(a.distance_m), y_of(a.stability, 1.0));
    if (k + 1 < n) {
      const PredictedSampleView& b = p.samples[k + 1];
      if (b.placed && Ok(b.stability) && Ok(b.distance_m)) {
        // A segment takes the worse end's colour: a band is entered where it is drawn.
        rs_.Line(pa, {x_of(b.distance_m), y_of(b.stability, 1.0)}, 2.0,
                 StabilityColor(std::min(a.stability, b.stability), p));
      }
    }
    rs_.Disc(pa, 2.0, StabilityColor(a.stability, p));
  }
}

/// A vertical marker per riser (green: climbable, red: not) with the pod, its height
/// and the climb margin predicted at contact; labels alternate between two rows.
void DashboardRenderer::Frame::PredictionRisers(const cv::Rect& plot, double horizon_m) {
  const PredictionView& p = in_.prediction;
  const std::size_t n = std::min(p.n_risers, kMaxRisersAhead);
  for (std::size_t i = 0; i < n; ++i) {
    const RiserView& rv = p.risers[i];
    if (!Ok(rv.distance_m) || !Ok(rv.height_m) || rv.distance_m < 0.0 || rv.distance_m > horizon_m) continue;
    const double x = plot.x + rv.distance_m / horizon_m * (plot.width - 1);
    const cv::Scalar col = rv.climbable ? colors::kPredictionOk : colors::kPredictionCritical;
    rs_.Line({x, static_cast<double>(plot.y + 1)}, {x, static_cast<double>(plot.y + plot.height - 2)}, 2.0,
             col, false);
    ++layout_.prediction_riser_markers;
    TextBuf label(PodName(rv.pod));
    label << (rv.complete ? " " : " >");
    label.Signed(rv.height_m, 2) << " m, margin ";
    TextBuf margin;
    if (Ok(rv.climb_margin)) {
      margin.Fixed(rv.climb_margin, 2);
    } else {
      margin << "?";
    }
    const int w = glyphs_.Width(label, 0.38, 1) + glyphs_.Width(margin, 0.38, 1);
    // Right of the marker in the left half, left of it in the right half: inside the plot.
    const int tx = x < plot.x + plot.width / 2 ? static_cast<int>(x) + 5 : static_cast<int>(x) - 5 - w;
    const int ty = plot.y + 13 + static_cast<int>(i % 2) * 15;
    Text(label, {tx, ty}, 0.38, kText);
    Text(margin, {tx + glyphs_.Width(label, 0.38, 1), ty}, 0.38, col);
  }
}

/// Right of the plot: the least stability and where, how far the path is traced, the
/// first distance the wheel rate limit is reached, and the prediction's age.
void DashboardRenderer::Frame::PredictionSummary(int x, int y) {
  const PredictionView& p = in_.prediction;
  Text("min stability", {x, y}, 0.38, kDim);
  if (Ok(p.min_stability)) {
    TextBuf t;
    t.Fixed(p.min_stability, 2);
    if (Ok(p.min_stability_distance_m)) {
      t << " at ";
      t.Fixed(p.min_stability_distance_m, 2) << " m";
    }
    Text(t, {x, y + 16}, 0.45, StabilityColor(p.min_stability, p));
  } else {
    MarkNoData("min_stability");
    Text("no data", {x, y + 16}, 0.45, kNoDataColor);
  }
  TextBuf traced("traced ");
  if (Ok(p.known_ahead_m)) {
    traced.Fixed(p.known_ahead_m, 2) << " m ahead";
  } else {
    traced << "?";
  }
  Text(traced, {x, y + 34}, 0.38, kDim);
  double limit_at = kNoData;
  for (std::size_t k = 0; k < std::min(p.n_samples, kMaxPredictedSamples); ++k) {
    if (p.samples[k].saturates && p.samples[k].placed) {
      limit_at = p.samples[k].distance_m;
      break;
    }
  }
  if (Ok(limit_at)) {
    Text(TextBuf("wheel limit at ").Fixed(limit_at, 2) << " m", {x, y + 50}, 0.38,
         colors::kPredictionCritical);
  } else {
    Text("wheel rates ok", {x, y + 50}, 0.38, kDim);
  }
  if (Ok(p.age_s)) {
    Text(TextBuf("age ").Fixed(p.age_s * 1e3, 0) << " ms", {x, y + 66}, 0.38,
         layout_.prediction_stale ? kBad : kDim);
  }
}

}  // namespace rover::dashboard
