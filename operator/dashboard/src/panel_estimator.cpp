// The estimator panel: passive joints and contact angles with their 1-sigma,
// per-pod slip, and whether the vehicle drives degraded on an uncertain
// estimate.
#include <algorithm>
#include <string_view>

#include "frame.hpp"

namespace rover::dashboard {
namespace {
constexpr int kHeaderBaseline = 36;
constexpr int kFirstRowBaseline = 56;
constexpr int kRowPitch = 18;
constexpr int kBottomInset = 12;  ///< the |B|min line, from the panel's bottom
// Columns, from the text inset.
constexpr int kAlphaColumn = 56;
constexpr int kBetaColumn = 164;
constexpr int kGammaColumn = 272;
constexpr int kSlipColumn = 390;
constexpr int kContactColumn = 446;
constexpr double kScale = 0.38;
constexpr double kWarnSigmaDeg = 3.0;  ///< a 1-sigma above this is drawn in the warning color
// The badge at the right of the title line.
constexpr int kBadgeWidth = 226;
constexpr int kBadgeHeight = 20;
constexpr int kBadgeTop = 4;
// The bottom line: |B|min, cond(D), then the SINGULAR and SLIPPING flags. Each item
// starts at its column, or kItemGap after the text before it when that text is wider
// than its column allows: a large cond(D) (near a singular configuration, exactly when
// SINGULAR shows) pushes the flags right instead of running under them.
constexpr double kBottomScale = 0.42;
constexpr double kFlagScale = 0.45;
constexpr int kFlagThickness = 1;
constexpr int kBMinValueColumn = 55;
constexpr int kConditionLabelColumn = 125;
constexpr int kConditionValueColumn = 190;
constexpr int kSingularColumn = 250;
constexpr int kSlippingColumn = 340;
constexpr int kItemGap = 10;           ///< [px] least space between two items of the bottom line
constexpr int kBottomTextHeight = 12;  ///< [px] above the baseline, for Layout's rectangles
/// A bottom-line number at or above this is shown with three significant digits
/// ("1.2e+06"): the fixed form of a near-singular cond(D) would take a dozen digits.
constexpr double kFixedFormLimit = 1e5;
}  // namespace

void DashboardRenderer::Frame::EstimatorPanel() {
  const cv::Rect& r = layout_.estimator_panel;
  PanelFrame(r, "estimate +/- 1 sigma [deg]");
  if (!s_.has_state) {
    NoDataPanel(r, "estimator");
    return;
  }
  const ConfidenceView& c = s_.confidence;
  const int x0 = r.x + layout::kTitleInsetX;
  const cv::Rect badge(r.x + r.width - kBadgeWidth - 6, r.y + kBadgeTop, kBadgeWidth, kBadgeHeight);
  if (c.estimate_uncertain) {
    layout_.uncertain_badge = badge;
    rs_.FillRect(badge, colors::kUncertainBadge);
    Text("DEGRADED: uncertain estimate", {badge.x + 7, badge.y + 15}, 0.42, {0, 0, 0}, 1);
  } else {
    Text("estimate confident", {badge.x + 100, badge.y + 15}, kScale, kGood);
  }
  const int yh = r.y + kHeaderBaseline;
  Text("alpha", {x0 + kAlphaColumn, yh}, kScale, kDim);
  Text("beta", {x0 + kBetaColumn, yh}, kScale, kDim);
  Text("gamma", {x0 + kGammaColumn, yh}, kScale, kDim);
  Text("slip", {x0 + kSlipColumn, yh}, kScale, kDim);
  Text("contact", {x0 + kContactColumn, yh}, kScale, kDim);

  // Rows in the wire order [front, central, rear].
  for (int i = 0; i < 3; ++i) EstimatorRow(i, x0, r.y + kFirstRowBaseline + i * kRowPitch);
  EstimatorBottomLine(x0, r.y + r.height - kBottomInset);
}

/// One pod's row: alpha, beta, gamma with their sigmas, slip and contact. The
/// central pod (row 1) has no passive joints and no contact flag.
void DashboardRenderer::Frame::EstimatorRow(int i, int x0, int y) {
  const ConfidenceView& c = s_.confidence;
  static constexpr const char* kNames[3] = {"front", "central", "rear"};
  static constexpr const char* kLabels[3][7] = {
      {"front.alpha", "front.alpha_sigma", "front.beta", "front.beta_sigma", "front.gamma",
       "front.gamma_sigma", "front.slip"},
      {"", "", "", "", "gamma0", "central.gamma_sigma", "central.slip"},
      {"rear.alpha", "rear.alpha_sigma", "rear.beta", "rear.beta_sigma", "rear.gamma", "rear.gamma_sigma",
       "rear.slip"}};
  const EndPodView* pods[3] = {&s_.front, nullptr, &s_.rear};
  const auto k = static_cast<std::size_t>(i);
  const EndPodView* p = pods[i];
  Text(kNames[i], {x0, y}, kScale, kText);
  auto pm = [&](int column, double v, double sd, const char* lv, const char* ls) {
    const int x = x0 + column;
    if (!Ok(v)) {
      MarkNoData(lv);
      Text("no data", {x, y}, kScale, kNoDataColor);
      return;
    }
    TextBuf t;
    t.Signed(v * kRadToDeg, 1);
    if (Ok(sd)) {
      t << " +/- ";
      t.Fixed(sd * kRadToDeg, 2);
    } else {
      MarkNoData(ls);
      t << " +/- ?";
    }
    Text(t, {x, y}, kScale, Ok(sd) && sd * kRadToDeg > kWarnSigmaDeg ? kWarn : kText);
  };
  if (p != nullptr) {
    pm(kAlphaColumn, p->alpha_rad, p->alpha_sigma_rad, kLabels[i][0], kLabels[i][1]);
    pm(kBetaColumn, p->beta_rad, p->beta_sigma_rad, kLabels[i][2], kLabels[i][3]);
  } else {
    Text("-", {x0 + kAlphaColumn, y}, kScale, kDim);
    Text("-", {x0 + kBetaColumn, y}, kScale, kDim);
  }
  const double gamma = p != nullptr ? p->gamma_rad : s_.gamma0_rad;
  // The state's per-pod sigma; an end pod's own estimate message as fallback.
  double gamma_sd = c.gamma_sigma_rad[k];
  if (!Ok(gamma_sd) && p != nullptr) gamma_sd = p->gamma_sigma_rad;
  pm(kGammaColumn, gamma, gamma_sd, kLabels[i][4], kLabels[i][5]);
  Value(kLabels[i][6], c.pod_slip_mps[k], 3, "", {x0 + kSlipColumn, y}, kScale,
        c.pod_slipping[k] ? kBad : kText, true);
  if (p == nullptr) {
    Text("-", {x0 + kContactColumn + 10, y}, kScale, kDim);
  } else if (p->has_contact) {
    Text(p->in_contact ? "yes" : "NO", {x0 + kContactColumn + 10, y}, kScale, p->in_contact ? kGood : kWarn);
  } else {
    MarkNoData(i == 0 ? "front.contact" : "rear.contact");
    Text("no data", {x0 + kContactColumn, y}, kScale, kNoDataColor);
  }
}

/// The bottom line: |B|min, cond(D), and the SINGULAR and SLIPPING flags, each
/// item placed at its column or after the previous one when that is wider.
void DashboardRenderer::Frame::EstimatorBottomLine(int x0, int y) {
  const ConfidenceView& c = s_.confidence;
  int line_end = x0 - kItemGap;  // right end of the last item drawn on the bottom line
  const auto item = [&](std::string_view text, int column, double scale, const cv::Scalar& color,
                        int thickness = 1) {
    const int x = std::max(x0 + column, line_end + kItemGap);
    Text(text, {x, y}, scale, color, thickness);
    const int width = glyphs_.Width(text, scale, thickness);
    line_end = x + width;
    return cv::Rect(x, y - kBottomTextHeight, width, kBottomTextHeight);
  };
  const auto number = [&](const char* label, double v, int decimals, int column) {
    if (!Ok(v)) {
      MarkNoData(label);
      return item("no data", column, kBottomScale, kNoDataColor);
    }
    TextBuf t;
    if (v >= kFixedFormLimit) {
      t.Sci(v);
    } else {
      t.Fixed(v, decimals);
    }
    return item(t, column, kBottomScale, kText);
  };
  item("|B|min", 0, kBottomScale, kDim);
  number("b_min_abs", s_.b_min_abs, 3, kBMinValueColumn);
  item("cond(D)", kConditionLabelColumn, kBottomScale, kDim);
  layout_.condition_value = number("d_condition", s_.d_condition, 1, kConditionValueColumn);
  layout_.singular_label = cv::Rect();
  if (s_.singular) {
    layout_.singular_label = item("SINGULAR", kSingularColumn, kFlagScale, kBad, kFlagThickness);
  }
  if (c.pod_slipping[0] || c.pod_slipping[1] || c.pod_slipping[2]) {
    item("SLIPPING", kSlippingColumn, kFlagScale, kBad, kFlagThickness);
  }
}

}  // namespace rover::dashboard
