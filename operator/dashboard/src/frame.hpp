#pragma once
// Internal to the renderer: the colors, number formatting and geometry
// helpers every panel uses, the named layout (panel rectangles and the
// measures shared between panels), and the Frame class whose methods draw the
// panels, one file per panel (panel_*.cpp).
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "glyphs.hpp"
#include "raster.hpp"
#include "rover/common/units.hpp"
#include "rover/dashboard/renderer.hpp"

namespace rover::dashboard {
namespace render_detail {

constexpr int kWidth = 1280;
constexpr int kHeight = 720;

inline const cv::Scalar kPanel{36, 36, 36};
inline const cv::Scalar kBorder{80, 80, 80};
inline const cv::Scalar kText{225, 225, 225};
inline const cv::Scalar kDim{150, 150, 150};
inline const cv::Scalar kNoDataColor{110, 110, 200};  // muted red: clearly "missing"
inline const cv::Scalar kGood{90, 200, 90};
inline const cv::Scalar kWarn{40, 180, 240};
inline const cv::Scalar kBad{60, 60, 230};
inline const cv::Scalar kCmd{230, 160, 60};    // blue-ish
inline const cv::Scalar kLim{60, 210, 230};    // yellow
inline const cv::Scalar kMeas{100, 220, 100};  // green
inline const cv::Scalar kSigma{60, 200, 255};
inline const cv::Scalar kSigmaC{230, 160, 60};
inline const cv::Scalar kTerrainFill{40, 58, 78};
inline const cv::Scalar kTerrainLine{90, 130, 170};
inline const cv::Scalar kRoverBody{150, 150, 150};
inline const cv::Scalar kPod{200, 200, 200};
inline const cv::Scalar kWheel{70, 70, 70};
inline const cv::Scalar kJoint{0, 200, 255};
inline const cv::Scalar kTraction{80, 230, 80};
inline const cv::Scalar kBand{45, 95, 45};           // gamma 1-sigma band: dark green
inline const cv::Scalar kBandSlipping{20, 90, 170};  // ... of a slipping pod: dark orange

inline bool Ok(double v) { return std::isfinite(v); }

/// A line of text built without allocation: fixed storage, numbers printed
/// with snprintf into it; anything past the capacity is cut off.
class TextBuf {
 public:
  static constexpr std::size_t kCapacity = 192;
  TextBuf() { buf_[0] = '\0'; }
  TextBuf(std::string_view s) { *this << s; }  // NOLINT: implicit, as for std::string
  TextBuf& operator<<(std::string_view s) {
    const std::size_t k = std::min(s.size(), kCapacity - 1 - n_);
    std::memcpy(buf_ + n_, s.data(), k);
    n_ += k;
    buf_[n_] = '\0';
    return *this;
  }
  TextBuf& operator<<(char c) { return *this << std::string_view(&c, 1); }
  /// v with `decimals` decimals ("%.*f").
  TextBuf& Fixed(double v, int decimals) { return Took(std::snprintf(End(), Room(), "%.*f", decimals, v)); }
  /// The same with a sign ("%+.*f").
  TextBuf& Signed(double v, int decimals) { return Took(std::snprintf(End(), Room(), "%+.*f", decimals, v)); }
  /// Three significant digits ("%.3g").
  TextBuf& Sci(double v) { return Took(std::snprintf(End(), Room(), "%.3g", v)); }
  TextBuf& Int(unsigned long long v) { return Took(std::snprintf(End(), Room(), "%llu", v)); }
  /// Cuts to `keep` characters plus "..." when longer than `max`.
  void Ellipsize(std::size_t max, std::size_t keep) {
    if (n_ <= max) return;
    n_ = std::min(keep, n_);
    buf_[n_] = '\0';
    *this << "...";
  }
  [[nodiscard]] std::string_view view() const { return {buf_, n_}; }
  [[nodiscard]] std::size_t size() const { return n_; }
  operator std::string_view() const { return view(); }  // NOLINT: passes as text

 private:
  char* End() { return buf_ + n_; }
  [[nodiscard]] std::size_t Room() const { return kCapacity - n_; }
  TextBuf& Took(int printed) {
    if (printed > 0) n_ = std::min(n_ + static_cast<std::size_t>(printed), kCapacity - 1);
    return *this;
  }
  char buf_[kCapacity];
  std::size_t n_ = 0;
};

/// Smallest 1, 2 or 5 x 10^k >= v (v > 0): stable plot ranges that change in steps.
inline double NiceCeil(double v) {
  if (!(v > 0.0) || !Ok(v)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= v * (1.0 - 1e-12)) return m * p;
  }
  return 10.0 * p;
}

/// Smallest 1.5, 3 or 6 x 10^k >= v: a range with three nice grid steps.
inline double NiceCeil3(double v) {
  if (!(v > 0.0) || !Ok(v)) return 1.5;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {0.6, 1.5, 3.0, 6.0, 15.0}) {
    if (m * p >= v * (1.0 - 1e-12)) return m * p;
  }
  return 15.0 * p;
}

/// Pixel from a double coordinate; clamped so absurd inputs (1e300, NaN) give
/// an off-screen point instead of an out-of-range conversion.
inline cv::Point Pt(double x, double y) {
  auto c = [](double v) { return Ok(v) ? static_cast<int>(std::lround(std::clamp(v, -1e6, 1e6))) : -100000; };
  return {c(x), c(y)};
}

/// Sagittal (x, z) point.
struct P2 {
  double x;
  double z;
};

/// Ry(angle) applied to (x, z) (MODEL.md: + = nose down): x' = c x + s z, z' = -s x + c z.
inline P2 RotY(P2 p, double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  return {c * p.x + s * p.z, -s * p.x + c * p.z};
}

}  // namespace render_detail

/// The fixed 1280x720 layout: where each panel sits. Values inside a panel
/// are named at the top of its panel_*.cpp.
namespace layout {
inline const cv::Rect kBanner{0, 0, render_detail::kWidth, 50};
inline const cv::Rect kSideView{8, 56, 752, 330};
inline const cv::Rect kPredictionPanel{8, 392, 752, 120};
inline const cv::Rect kSigmaPanel{8, 518, 752, 194};
inline const cv::Rect kTwistPanel{768, 56, 504, 176};
inline const cv::Rect kWheelPanel{768, 238, 504, 186};
inline const cv::Rect kEstimatorPanel{768, 430, 504, 140};
inline const cv::Rect kLinkPanel{768, 576, 504, 136};
constexpr int kTitleInsetX = 8;            ///< panel title and first column, from the panel's left edge
constexpr int kTitleBaseline = 18;         ///< panel title baseline, from the panel's top
constexpr double kTitleScale = 0.5;        ///< panel title font scale
constexpr double kNoDataPanelScale = 0.8;  ///< the big "no data" of an empty panel
}  // namespace layout

using namespace render_detail;  // internal header: the panels use the helpers unqualified

/// Side-view geometry in B's x-z plane [m] (MODEL.md default unless the
/// description says otherwise).
/// The side view's camera: world (x, z) -> panel pixels, following the body
/// origin O at (X, Z); the body frame B is pitched by `pitch` about y.
struct SideCamera {
  double X;
  double Z;
  double pitch;
  double cx;   ///< O's pixel column in the panel
  double cy;   ///< O's pixel row in the panel
  double ppm;  ///< pixels per metre
  [[nodiscard]] cv::Point2d W2P(P2 w) const {
    return cv::Point2d(cx + (w.x - X) * ppm, cy - (w.z - Z) * ppm);
  }
  [[nodiscard]] P2 B2W(P2 b) const {
    const P2 rw = RotY(b, pitch);
    return P2{X + rw.x, Z + rw.z};
  }
  [[nodiscard]] cv::Point2d B2P(P2 b) const { return W2P(B2W(b)); }
};

struct SideGeometry {
  double R = 0.24;
  P2 C0{0.0, 0.12};
  P2 J[2]{{0.0, 0.0}, {0.0, 0.0}};  // front, rear
  P2 JC[2]{{0.55, 0.12}, {-0.55, 0.12}};
};

/// One frame's drawing state; every panel is one method, defined in its own file.
class DashboardRenderer::Frame {
 public:
  Frame(const DashboardOptions& options, const DashboardInput& input, cv::Mat& canvas, Layout& layout,
        NoDataList& no_data, Scratch& scratch)
      : o_(options),
        in_(input),
        s_(input.state),
        d_(input.description),
        img_(canvas),
        layout_(layout),
        no_data_(no_data),
        scratch_(scratch),
        rs_(canvas, scratch.raster),
        glyphs_(GlyphCache::Instance()) {}

  void Draw();

 private:
  // ---- small helpers ---------------------------------------------------------
  void Text(std::string_view text, cv::Point at, double scale = 0.45, const cv::Scalar& color = kText,
            int thickness = 1) {
    TextIn(img_, text, at, scale, color, thickness);
  }
  void TextIn(cv::Mat& roi, std::string_view text, cv::Point at, double scale, const cv::Scalar& color,
              int thickness = 1) {
    if (!GlyphCache::Cached(scale, thickness)) ++layout_.uncached_text;
    glyphs_.Draw(roi, text, at, scale, thickness, color);
  }
  /// The value, or "no data" (recorded under label) when it is not finite.
  void Value(const char* label, double v, int decimals, const char* unit, cv::Point at, double scale = 0.45,
             const cv::Scalar& color = kText, bool sign = false) {
    if (!Ok(v)) {
      MarkNoData(label);
      Text("no data", at, scale, kNoDataColor);
      return;
    }
    TextBuf t;
    if (sign) {
      t.Signed(v, decimals);
    } else {
      t.Fixed(v, decimals);
    }
    if (unit[0] != '\0') t << ' ' << unit;
    Text(t, at, scale, color);
  }
  void MarkNoData(const char* label) { no_data_.Add(label); }
  void PanelFrame(const cv::Rect& r, std::string_view title) {
    rs_.FillRect(r, kPanel);
    rs_.StrokeRect(r, kBorder);
    Text(title, {r.x + layout::kTitleInsetX, r.y + layout::kTitleBaseline}, layout::kTitleScale, kText, 1);
  }
  void NoDataPanel(const cv::Rect& r, const char* label) {
    MarkNoData(label);
    Text("no data", {r.x + r.width / 2 - 45, r.y + r.height / 2 + 8}, layout::kNoDataPanelScale, kNoDataColor,
         2);
  }

  // ---- panels (panel_*.cpp) --------------------------------------------------
  void Banner();
  SideGeometry ResolveGeometry();
  void SideView();
  void SideTerrain(cv::Mat& roi, Raster& rr, const SideCamera& cam, bool has_pos);
  void SideScale(cv::Mat& roi, Raster& rr, const SideCamera& cam, bool has_pos);
  void SideRover(cv::Mat& roi, Raster& rr, const SideCamera& cam, const SideGeometry& g);
  void SideEndPodLabels(cv::Mat& roi, Raster& rr, const SideCamera& cam, const SideGeometry& g, int i, P2 c_b,
                        bool pod_known, double alpha);
  void SideWheel(Raster& rr, const SideCamera& cam, P2 c_b, double radius_px);
  void SideTraction(cv::Mat& roi, Raster& rr, const SideCamera& cam, double wheel_r_m, int wire_pod, P2 c_b,
                    double contact_elev_b, bool in_contact, std::string_view label);
  template <typename B2PFn>
  void GammaBand(cv::Mat& roi, Raster& rr, int wire_pod, P2 g_b, double elev_b, const B2PFn& b2p);
  void EllipseOverlay(cv::Mat& roi, Raster& rr, cv::Point2d o_px, double pitch);
  static void DrawEllipse(Raster& roi, cv::Point2d c, double a, double b, double e_img,
                          const cv::Scalar& color, int thickness);
  void PredictionPanel();
  void PredictionWarning(const cv::Rect& box);
  void PredictionAxes(const cv::Rect& plot, double horizon_m);
  void PredictionCurve(const cv::Rect& plot, double horizon_m);
  void PredictionRisers(const cv::Rect& plot, double horizon_m);
  void PredictionSummary(int x, int y);
  void SigmaPanel();
  void Timeline(const cv::Rect& plot);
  void TwistPanel();
  void WheelPanel();
  void EstimatorPanel();
  void EstimatorRow(int i, int x0, int y);
  void EstimatorBottomLine(int x0, int y);
  void LinkPanel();
  void LinkOperatorRow(int x0, int xv, int y);
  void LinkVehicleLoopRow(int x0, int xv, int y);

  const DashboardOptions& o_;
  const DashboardInput& in_;
  const VehicleView& s_;
  const DescriptionView& d_;
  cv::Mat& img_;
  Layout& layout_;
  NoDataList& no_data_;
  Scratch& scratch_;
  Raster rs_;  ///< draws on the whole canvas
  const GlyphCache& glyphs_;
};

}  // namespace rover::dashboard
