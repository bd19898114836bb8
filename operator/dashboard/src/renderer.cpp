#include "rover/dashboard/renderer.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>

#include "rover/dashboard/snapshot.hpp"

namespace rover::dashboard {
namespace {

constexpr int kWidth = 1280;
constexpr int kHeight = 720;
constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

const cv::Scalar kPanel{36, 36, 36};
const cv::Scalar kBorder{80, 80, 80};
const cv::Scalar kText{225, 225, 225};
const cv::Scalar kDim{150, 150, 150};
const cv::Scalar kNoDataColor{110, 110, 200};  // muted red: clearly "missing"
const cv::Scalar kGood{90, 200, 90};
const cv::Scalar kWarn{40, 180, 240};
const cv::Scalar kBad{60, 60, 230};
const cv::Scalar kCmd{230, 160, 60};   // blue-ish
const cv::Scalar kLim{60, 210, 230};   // yellow
const cv::Scalar kMeas{100, 220, 100}; // green
const cv::Scalar kSigma{60, 200, 255};
const cv::Scalar kSigmaC{230, 160, 60};
const cv::Scalar kTerrainFill{40, 58, 78};
const cv::Scalar kTerrainLine{90, 130, 170};
const cv::Scalar kRoverBody{150, 150, 150};
const cv::Scalar kPod{200, 200, 200};
const cv::Scalar kWheel{70, 70, 70};
const cv::Scalar kJoint{0, 200, 255};
const cv::Scalar kTraction{80, 230, 80};

bool Ok(double v) { return std::isfinite(v); }

std::string Num(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}
std::string SignedNum(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%+.*f", decimals, v);
  return buf;
}
std::string Sci(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

/// Smallest 1, 2 or 5 x 10^k >= v (v > 0): stable plot ranges that change in steps.
double NiceCeil(double v) {
  if (!(v > 0.0) || !Ok(v)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= v * (1.0 - 1e-12)) return m * p;
  }
  return 10.0 * p;
}

/// Smallest 1.5, 3 or 6 x 10^k >= v: a range with three nice grid steps.
double NiceCeil3(double v) {
  if (!(v > 0.0) || !Ok(v)) return 1.5;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {0.6, 1.5, 3.0, 6.0, 15.0}) {
    if (m * p >= v * (1.0 - 1e-12)) return m * p;
  }
  return 15.0 * p;
}

/// Pixel from a double coordinate; clamped so absurd inputs (1e300, NaN) give
/// an off-screen point instead of an out-of-range conversion.
cv::Point Pt(double x, double y) {
  auto c = [](double v) {
    return Ok(v) ? static_cast<int>(std::lround(std::clamp(v, -1e6, 1e6))) : -100000;
  };
  return {c(x), c(y)};
}

/// Sagittal (x, z) point.
struct P2 {
  double x;
  double z;
};

/// Ry(angle) applied to (x, z) (MODEL.md: + = nose down): x' = c x + s z, z' = -s x + c z.
P2 RotY(P2 p, double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  return {c * p.x + s * p.z, -s * p.x + c * p.z};
}


}  // namespace

cv::Scalar ModeColor(Mode mode) {
  switch (mode) {
    case Mode::kDriving: return {60, 180, 60};          // green
    case Mode::kStopped:
    case Mode::kStoppedNoCommand: return {0, 190, 255}; // amber
    case Mode::kEstop: return {40, 40, 220};            // red
    case Mode::kDegraded: return {0, 120, 255};         // orange
    case Mode::kStarting:
    case Mode::kNoState: return {128, 128, 128};         // grey
  }
  return {128, 128, 128};
}

Ellipse2d ProjectEllipsoidToXZ(const std::array<double, 3>& semi_axes,
                               const std::array<double, 9>& axes_col_major) {
  // M = sum_k s_k^2 [u_kx u_kz]^T [u_kx u_kz]; the projection's semi-axes are
  // sqrt(eig(M)) and its major axis the top eigenvector.
  double m_xx = 0.0;
  double m_xz = 0.0;
  double m_zz = 0.0;
  for (double v : axes_col_major) {
    if (!Ok(v)) return {};  // a broken axis set is no data, even in its y entries
  }
  for (std::size_t k = 0; k < 3; ++k) {
    const double s = semi_axes[k];
    const double ux = axes_col_major[3 * k];
    const double uz = axes_col_major[3 * k + 2];
    if (!Ok(s) || !Ok(ux) || !Ok(uz) || s < 0.0) return {};
    m_xx += s * s * ux * ux;
    m_xz += s * s * ux * uz;
    m_zz += s * s * uz * uz;
  }
  const double mean = 0.5 * (m_xx + m_zz);
  const double radius = std::hypot(0.5 * (m_xx - m_zz), m_xz);
  Ellipse2d e;
  e.major = std::sqrt(std::max(mean + radius, 0.0));
  e.minor = std::sqrt(std::max(mean - radius, 0.0));
  e.angle_rad = 0.5 * std::atan2(2.0 * m_xz, m_xx - m_zz);
  return e;
}

double BodyPitchRad(const Quat& q) {
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (!Ok(n) || n < 1e-9) return kNoData;
  const double w = q.w / n;
  const double x = q.x / n;
  const double y = q.y / n;
  const double z = q.z / n;
  // x_B in W is R_WB's first column; with x_B = (cos p, ., -sin p), p = nose-down pitch.
  const double xb_x = 1.0 - 2.0 * (y * y + z * z);
  const double xb_z = 2.0 * (x * z - w * y);
  return std::atan2(-xb_z, xb_x);
}

/// One frame's drawing state; every panel is one method.
class DashboardRenderer::Frame {
 public:
  Frame(const DashboardOptions& options, const DashboardInput& input, cv::Mat& canvas,
        Layout& layout, std::vector<std::string>& no_data)
      : o_(options), in_(input), s_(input.state), d_(input.description), img_(canvas),
        layout_(layout), no_data_(no_data) {}

  void Draw() {
    img_.setTo(colors::kBackground);
    layout_ = Layout{};
    layout_.banner = {0, 0, kWidth, 50};
    layout_.side_view = {8, 56, 752, 420};
    layout_.sigma_panel = {8, 482, 752, 230};
    layout_.twist_panel = {768, 56, 504, 196};
    layout_.wheel_panel = {768, 258, 504, 186};
    layout_.estimator_panel = {768, 450, 504, 120};
    layout_.link_panel = {768, 576, 504, 136};
    Banner();
    SideView();
    SigmaPanel();
    TwistPanel();
    WheelPanel();
    EstimatorPanel();
    LinkPanel();
  }

 private:
  // ---- small helpers ---------------------------------------------------------
  void Text(const std::string& text, cv::Point at, double scale = 0.45,
            const cv::Scalar& color = kText, int thickness = 1) {
    cv::putText(img_, text, at, kFont, scale, color, thickness, cv::LINE_AA);
  }
  void TextIn(cv::Mat& roi, const std::string& text, cv::Point at, double scale,
              const cv::Scalar& color, int thickness = 1) {
    cv::putText(roi, text, at, kFont, scale, color, thickness, cv::LINE_AA);
  }
  /// The value, or "no data" (recorded under label) when it is not finite.
  void Value(const char* label, double v, int decimals, const char* unit, cv::Point at,
             double scale = 0.45, const cv::Scalar& color = kText, bool sign = false) {
    if (!Ok(v)) {
      MarkNoData(label);
      Text("no data", at, scale, kNoDataColor);
      return;
    }
    std::string t = sign ? SignedNum(v, decimals) : Num(v, decimals);
    if (unit[0] != '\0') {
      t += ' ';
      t += unit;
    }
    Text(t, at, scale, color);
  }
  void MarkNoData(const char* label) { no_data_.emplace_back(label); }
  void PanelFrame(const cv::Rect& r, const std::string& title) {
    cv::rectangle(img_, r, kPanel, cv::FILLED);
    cv::rectangle(img_, r, kBorder, 1);
    Text(title, {r.x + 8, r.y + 18}, 0.5, kText, 1);
  }
  void NoDataPanel(const cv::Rect& r, const char* label) {
    MarkNoData(label);
    Text("no data", {r.x + r.width / 2 - 45, r.y + r.height / 2 + 8}, 0.8, kNoDataColor, 2);
  }

  // ---- banner ----------------------------------------------------------------
  void Banner() {
    const Mode mode = s_.has_state ? s_.mode : Mode::kNoState;
    const cv::Rect& r = layout_.banner;
    const cv::Scalar bg = ModeColor(mode);
    cv::rectangle(img_, r, bg, cv::FILLED);
    const cv::Scalar fg = mode == Mode::kEstop ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0);
    Text(std::string(ModeName(mode)), {16, 36}, 1.0, fg, 2);
    std::string detail;
    if (!s_.has_state) {
      MarkNoData("state");
      detail = "no vehicle state received";
    } else {
      detail = s_.mode_detail;
      if (s_.estop_latched && mode != Mode::kEstop) detail += "  [e-stop latched]";
    }
    if (Ok(in_.link.state_age_s) && in_.link.state_age_s > 1.0) {
      detail += "  STATE STALE " + Num(in_.link.state_age_s, 1) + " s";
    }
    if (detail.size() > 60) detail = detail.substr(0, 57) + "...";
    Text(detail, {400, 32}, 0.55, fg, 1);
    std::string right;
    if (!s_.vehicle_id.empty()) right += s_.vehicle_id + "  ";
    if (s_.has_state) right += "seq " + std::to_string(s_.seq) + "  ";
    if (in_.wall_ns != 0) {
      const std::string t = FormatUtcBasic(in_.wall_ns);
      // 20261213T161500.123Z -> 16:15:00.1 UTC
      right += t.substr(9, 2) + ":" + t.substr(11, 2) + ":" + t.substr(13, 4) + " UTC";
    }
    int base = 0;
    const cv::Size size = cv::getTextSize(right, kFont, 0.5, 1, &base);
    Text(right, {kWidth - size.width - 12, 32}, 0.5, fg, 1);
  }

  // ---- side view -------------------------------------------------------------
  struct Geometry {
    double R = 0.24;
    P2 C0{0.0, 0.12};
    P2 J[2]{{0.0, 0.0}, {0.0, 0.0}};     // front, rear
    P2 JC[2]{{0.55, 0.12}, {-0.55, 0.12}};
  };

  Geometry ResolveGeometry() {
    Geometry g;  // MODEL.md default geometry unless the description says otherwise
    if (!d_.has_description) return g;
    // Implausible geometry (negative radius, metres-long pods) is drawn with
    // the defaults rather than trusted.
    auto plausible = [](double v, double lo, double hi) { return Ok(v) && v >= lo && v <= hi; };
    if (plausible(d_.wheel_radius_m, 0.01, 2.0)) g.R = d_.wheel_radius_m;
    if (plausible(d_.central_axle_b_m.x, -3.0, 3.0) && plausible(d_.central_axle_b_m.z, -3.0, 3.0)) {
      g.C0 = {d_.central_axle_b_m.x, d_.central_axle_b_m.z};
    }
    const PodGeometryView* pods[2] = {&d_.front, &d_.rear};
    for (int i = 0; i < 2; ++i) {
      const auto& p = *pods[i];
      if (plausible(p.pivot_b_m.x, -3.0, 3.0) && plausible(p.pivot_b_m.z, -3.0, 3.0)) {
        g.J[i] = {p.pivot_b_m.x, p.pivot_b_m.z};
      }
      if (plausible(p.axle_pod_m.x, -3.0, 3.0) && plausible(p.axle_pod_m.z, -3.0, 3.0)) {
        g.JC[i] = {p.axle_pod_m.x, p.axle_pod_m.z};
      }
    }
    return g;
  }

  void SideView() {
    const cv::Rect& r = layout_.side_view;
    PanelFrame(r, "side view (x-z of W)");
    cv::Mat roi = img_(r);
    const double ppm = o_.side_view_px_per_m;
    layout_.px_per_meter = ppm;
    const Geometry g = ResolveGeometry();
    if (!d_.has_description) {
      MarkNoData("description");
      TextIn(roi, "no description: default geometry", {300, 38}, 0.42, kNoDataColor);
    }

    const bool has_pos = s_.has_state && Ok(s_.position_w_m.x) && Ok(s_.position_w_m.z);
    const double X = has_pos ? s_.position_w_m.x : 0.0;
    const double Z = has_pos ? s_.position_w_m.z : 0.12;
    double pitch = s_.has_state ? BodyPitchRad(s_.orientation_wb) : kNoData;
    if (!Ok(pitch)) {
      MarkNoData("orientation");
      pitch = 0.0;
    }
    layout_.body_pitch_rad = pitch;
    const double cx = r.width * 0.42;
    const double cy = r.height * 0.56;
    // World (x, z) -> local pixel; camera follows the body origin O.
    auto W2P = [&](P2 w) { return cv::Point2d(cx + (w.x - X) * ppm, cy - (w.z - Z) * ppm); };
    auto B2W = [&](P2 b) {
      const P2 rw = RotY(b, pitch);
      return P2{X + rw.x, Z + rw.z};
    };
    auto B2P = [&](P2 b) { return W2P(B2W(b)); };

    // Terrain (world frame), when known and the rover's position is known.
    const bool terrain_known = d_.terrain_x_m.size() >= 2 &&
                               d_.terrain_x_m.size() == d_.terrain_z_m.size();
    if (terrain_known && has_pos) {
      std::vector<cv::Point> poly;
      poly.reserve(d_.terrain_x_m.size() + 2);
      const double x_min = X - cx / ppm - 1.0;
      const double x_max = X + (r.width - cx) / ppm + 1.0;
      // Clip each segment to the visible x range (interpolating z), so long
      // segments that start off-screen still draw.
      auto add = [&](double x, double z) {
        const cv::Point2d p = W2P({x, z});
        const cv::Point q = Pt(p.x, std::clamp(p.y, -1000.0, 3000.0));
        if (poly.empty() || poly.back() != q) poly.push_back(q);
      };
      for (std::size_t i = 0; i + 1 < d_.terrain_x_m.size(); ++i) {
        double xa = d_.terrain_x_m[i];
        double za = d_.terrain_z_m[i];
        double xb = d_.terrain_x_m[i + 1];
        double zb = d_.terrain_z_m[i + 1];
        if (!Ok(xa) || !Ok(za) || !Ok(xb) || !Ok(zb) || xb < xa) continue;  // profile must be ordered
        if (xb < x_min || xa > x_max) continue;
        if (xb > xa) {
          const double slope = (zb - za) / (xb - xa);
          if (xa < x_min) { za += slope * (x_min - xa); xa = x_min; }
          if (xb > x_max) { zb -= slope * (xb - x_max); xb = x_max; }
        }
        add(xa, za);
        add(xb, zb);
      }
      if (poly.size() >= 2) {
        std::vector<cv::Point> fill = poly;
        fill.push_back({poly.back().x, r.height});
        fill.push_back({poly.front().x, r.height});
        cv::fillPoly(roi, std::vector<std::vector<cv::Point>>{fill}, kTerrainFill, cv::LINE_AA);
        cv::polylines(roi, poly, false, kTerrainLine, 2, cv::LINE_AA);
      }
      TextIn(roi, "terrain: " + (d_.terrain_name.empty() ? std::string("profile") : d_.terrain_name),
             {8, r.height - 30}, 0.42, kDim);
    } else {
      TextIn(roi, "terrain: unknown", {8, r.height - 30}, 0.42, kDim);
    }

    // World x ticks every 0.5 m along the bottom, and a 0.5 m scale bar.
    {
      const double x0 = X - cx / ppm;
      const double x1 = X + (r.width - cx) / ppm;
      // Integer loop: with an absurd X (1e300) "x += 0.5" would never advance.
      const double first = std::ceil(x0 / 0.5) * 0.5;
      for (int k = 0; k < 64; ++k) {
        const double x = first + 0.5 * k;
        if (!(x <= x1)) break;
        const int px = static_cast<int>(std::lround(cx + (x - X) * ppm));
        cv::line(roi, {px, r.height - 12}, {px, r.height - 4}, kDim, 1);
        if (px > 30 && px < r.width - 60) {
          TextIn(roi, Num(x, 1), {px - 12, r.height - 15}, 0.35, kDim);
        }
      }
      TextIn(roi, has_pos ? "x_W [m]" : "x_W [m] (position: no data)", {r.width - 220, r.height - 30},
             0.4, has_pos ? kDim : kNoDataColor);
      if (!has_pos) MarkNoData("position");
      const int bar = static_cast<int>(std::lround(0.5 * ppm));
      const int y0 = 185;
      cv::line(roi, {14, y0}, {14, y0 + bar}, kText, 2);
      cv::line(roi, {10, y0}, {18, y0}, kText, 1);
      cv::line(roi, {10, y0 + bar}, {18, y0 + bar}, kText, 1);
      TextIn(roi, "0.5 m", {22, y0 + bar / 2 + 5}, 0.42, kText);
    }

    // The rover: central body, three pods, wheels, joints, traction directions.
    const double alpha[2] = {s_.has_state ? s_.front.alpha_rad : kNoData,
                             s_.has_state ? s_.rear.alpha_rad : kNoData};
    const double beta[2] = {s_.has_state ? s_.front.beta_rad : kNoData,
                            s_.has_state ? s_.rear.beta_rad : kNoData};
    const double gamma[2] = {s_.has_state ? s_.front.gamma_rad : kNoData,
                             s_.has_state ? s_.rear.gamma_rad : kNoData};
    const EndPodView* pods[2] = {&s_.front, &s_.rear};
    const double R_px = g.R * ppm;
    auto draw_wheel = [&](P2 c_b) {
      const cv::Point2d c = B2P(c_b);
      cv::circle(roi, Pt(c.x, c.y), static_cast<int>(std::lround(R_px)), kWheel, cv::FILLED,
                 cv::LINE_AA);
      cv::circle(roi, Pt(c.x, c.y), static_cast<int>(std::lround(R_px)), kPod, 2, cv::LINE_AA);
      cv::circle(roi, Pt(c.x, c.y), 4, kPod, cv::FILLED, cv::LINE_AA);
    };
    auto draw_traction = [&](P2 c_b, double contact_elev_b, bool known, bool in_contact,
                             const std::string& label) {
      // x_K at elevation e in B; z_K = x_K rotated +90 deg; G = C - R z_K.
      if (!known) return;
      const P2 xk{std::cos(contact_elev_b), std::sin(contact_elev_b)};
      const P2 zk{-xk.z, xk.x};
      const P2 g_b{c_b.x - g.R * zk.x, c_b.z - g.R * zk.z};
      const cv::Point2d gp = B2P(g_b);
      const cv::Point2d tip = B2P({g_b.x + 0.22 * xk.x, g_b.z + 0.22 * xk.z});
      const cv::Scalar col = in_contact ? kTraction : kDim;
      cv::circle(roi, Pt(gp.x, gp.y), 4, col, cv::FILLED, cv::LINE_AA);
      cv::arrowedLine(roi, Pt(gp.x, gp.y), Pt(tip.x, tip.y), col, 2, cv::LINE_AA, 0, 0.25);
      TextIn(roi, label, Pt(tip.x + 4, tip.y + 4), 0.38, col);
    };

    // Central pod (pod 0): wheel at C0, contact angle gamma0.
    draw_wheel(g.C0);
    // End pods: C_j = J_j + Ry(alpha_j) Rx(beta_j) p_JC (sagittal projection).
    P2 C[2];
    bool pod_known[2];
    for (int i = 0; i < 2; ++i) {
      pod_known[i] = Ok(alpha[i]);
      const double a = pod_known[i] ? alpha[i] : 0.0;
      const double b = Ok(beta[i]) ? beta[i] : 0.0;
      const P2 jc_rolled{g.JC[i].x, g.JC[i].z * std::cos(b)};  // Rx(beta) on (x, 0, z)
      const P2 jc_b = RotY(jc_rolled, a);
      C[i] = {g.J[i].x + jc_b.x, g.J[i].z + jc_b.z};
      const cv::Point2d jp = B2P(g.J[i]);
      const cv::Point2d cp = B2P(C[i]);
      cv::line(roi, Pt(jp.x, jp.y), Pt(cp.x, cp.y), pod_known[i] ? kPod : kNoDataColor, 7,
               cv::LINE_AA);
      draw_wheel(C[i]);
    }
    // Body bracket from O up to the body, and the joints at J.
    {
      const cv::Point2d o = B2P({0.0, 0.0});
      const cv::Point2d top = B2P({0.0, 0.20});
      cv::line(roi, Pt(o.x, o.y), Pt(top.x, top.y), kRoverBody, 6, cv::LINE_AA);
      const cv::Point2d c0 = B2P(g.C0);
      cv::line(roi, Pt(o.x, o.y), Pt(c0.x, c0.y), kPod, 4, cv::LINE_AA);
    }
    // Central body outline on top of the wheels (it sits between them in y).
    const std::vector<P2> body_outline = {{-0.30, 0.20}, {0.30, 0.20}, {0.30, 0.40}, {-0.30, 0.40}};
    std::vector<cv::Point> body_px;
    for (const P2& p : body_outline) {
      const cv::Point2d q = B2P(p);
      body_px.push_back(Pt(q.x, q.y));
    }
    cv::polylines(roi, body_px, true, kRoverBody, 2, cv::LINE_AA);

    const char* pod_names[2] = {"front", "rear"};
    for (int i = 0; i < 2; ++i) {
      const cv::Point2d jp = B2P(g.J[i]);
      cv::circle(roi, Pt(jp.x, jp.y), 6, kJoint, 2, cv::LINE_AA);
      const cv::Point2d cp = B2P(C[i]);
      const int lx = static_cast<int>(std::lround(cp.x)) + (i == 0 ? -20 : -110);
      const int ly = static_cast<int>(std::lround(cp.y - R_px - 12));
      std::string label = std::string(i == 0 ? "alpha1 " : "alpha2 ");
      if (pod_known[i]) {
        label += SignedNum(alpha[i] * kRadToDeg, 1) + " deg";
        TextIn(roi, label, {lx, ly}, 0.42, kJoint);
      } else {
        MarkNoData(i == 0 ? "front.alpha" : "rear.alpha");
        TextIn(roi, label + "no data", {lx, ly}, 0.42, kNoDataColor);
      }
      const bool g_known = pod_known[i] && Ok(gamma[i]);
      const bool contact = !pods[i]->has_contact || pods[i]->in_contact;
      // Elevation of x_K in B: -(alpha + gamma) (rotations about y are nose-down).
      const double elev_b = g_known ? -(alpha[i] + gamma[i]) : 0.0;
      const double elev_w = elev_b - pitch;
      draw_traction(C[i], elev_b, g_known, contact,
                    g_known ? std::string("x_K") + (i == 0 ? "1 " : "2 ") +
                                  SignedNum(elev_w * kRadToDeg, 0) + " deg"
                            : std::string());
      if (!g_known) {
        MarkNoData(i == 0 ? "front.gamma" : "rear.gamma");
        const cv::Point2d c = B2P(C[i]);
        TextIn(roi, std::string(pod_names[i]) + " contact: no data", Pt(c.x - 60, c.y + R_px + 18),
               0.38, kNoDataColor);
      }
    }
    {
      const bool known = s_.has_state && Ok(s_.gamma0_rad);
      const double elev_b = known ? -s_.gamma0_rad : 0.0;
      draw_traction(g.C0, elev_b, known, true,
                    known ? "x_K0 " + SignedNum((elev_b - pitch) * kRadToDeg, 0) + " deg"
                          : std::string());
      if (!known) MarkNoData("gamma0");
    }
    // B axes at O: x_B (red), z_B (blue).
    {
      const cv::Point2d o = B2P({0.0, 0.0});
      const cv::Point2d xb = B2P({0.12, 0.0});
      const cv::Point2d zb = B2P({0.0, 0.12});
      cv::arrowedLine(roi, Pt(o.x, o.y), Pt(xb.x, xb.y), cv::Scalar(60, 60, 255), 2, cv::LINE_AA, 0, 0.3);
      cv::arrowedLine(roi, Pt(o.x, o.y), Pt(zb.x, zb.y), cv::Scalar(255, 120, 60), 2, cv::LINE_AA, 0, 0.3);
    }
    EllipseOverlay(roi, B2P({0.0, 0.0}), pitch);
    TextIn(roi, "body pitch " + (s_.has_state && Ok(BodyPitchRad(s_.orientation_wb))
                                     ? SignedNum(pitch * kRadToDeg, 1) + " deg (+ nose down)"
                                     : std::string("no data (drawn level)")),
           {r.width - 300, 20}, 0.42, kText);
  }

  void EllipseOverlay(cv::Mat& roi, cv::Point2d o_px, double pitch) {
    const cv::Rect& r = layout_.side_view;
    constexpr double kRadiusPx = 150.0;  // full-scale semi-axis on screen
    layout_.ellipse_center_px = {o_px.x + r.x, o_px.y + r.y};
    layout_.ellipse_overlay = cv::Rect(Pt(o_px.x + r.x - kRadiusPx - 4, o_px.y + r.y - kRadiusPx - 4),
                                       cv::Size(static_cast<int>(2 * kRadiusPx + 9),
                                                static_cast<int>(2 * kRadiusPx + 9))) & r;
    const TractionView& t = s_.traction;
    // Top left, clear of the overlay square (which starts 162 px right of the
    // panel edge) so the ellipse colors appear only in the ellipses there.
    const int legend_x = 60;
    int legend_y = 18;
    // Moment ellipsoid shadow on B's x-z plane (mx horizontal, mz vertical).
    const Ellipse2d m = s_.has_state ? ProjectEllipsoidToXZ(t.moment_semi_axes_nm, t.moment_axes_b)
                                     : Ellipse2d{};
    if (Ok(m.major) && m.major > 0.0 && Ok(m.minor) && Ok(m.angle_rad)) {
      const double full = NiceCeil(m.major);
      const double ppnm = kRadiusPx / full;  // full > 0 and finite: NiceCeil's contract
      layout_.px_per_newton_meter = ppnm;
      DrawEllipse(roi, o_px, m.major * ppnm, m.minor * ppnm, m.angle_rad - pitch,
                  colors::kMomentEllipse, 1);
      const int bar = static_cast<int>(std::lround(0.5 * full * ppnm));
      cv::line(roi, {legend_x, legend_y + 28}, {legend_x + bar, legend_y + 28},
               colors::kMomentEllipse, 2);
      TextIn(roi, "moment (mx-mz) " + Sci(0.5 * full) + " N*m", {legend_x, legend_y + 22}, 0.4,
             kText);
    } else {
      MarkNoData("moment_ellipse");
      TextIn(roi, "moment ellipse: no data", {legend_x, legend_y + 22}, 0.4, kNoDataColor);
    }
    legend_y += 26;
    // Sagittal force ellipse (fx horizontal, fz vertical), from the state's fields.
    const double a = s_.has_state ? t.sagittal_semi_axes_n[0] : kNoData;
    const double b = s_.has_state ? t.sagittal_semi_axes_n[1] : kNoData;
    const double phi = s_.has_state ? t.sagittal_major_angle_rad : kNoData;
    if (Ok(a) && Ok(b) && Ok(phi) && a > 0.0 && b >= 0.0) {
      const double major = std::max(a, b);
      const double full = NiceCeil(major);
      const double ppn = kRadiusPx / full;
      layout_.px_per_newton = ppn;
      DrawEllipse(roi, o_px, a * ppn, b * ppn, phi - pitch, colors::kForceEllipse, 2);
      const int bar = static_cast<int>(std::lround(0.5 * full * ppn));
      cv::line(roi, {legend_x, legend_y + 28}, {legend_x + bar, legend_y + 28},
               colors::kForceEllipse, 2);
      TextIn(roi, "force (fx-fz) " + Sci(0.5 * full) + " N", {legend_x, legend_y + 22}, 0.4,
             kText);
      TextIn(roi, "semi-axes " + Num(a, 0) + " / " + Num(b, 0) + " N, major at " +
                      SignedNum(phi * kRadToDeg, 0) + " deg in B",
             {legend_x, legend_y + 46}, 0.4, kText);
    } else {
      MarkNoData("force_ellipse");
      TextIn(roi, "force ellipse: no data", {legend_x, legend_y + 22}, 0.4, kNoDataColor);
    }
    const double tau = s_.has_state ? t.wheel_torque_limit_nm : kNoData;
    TextIn(roi, "tau_max " + (Ok(tau) ? Num(tau, 0) + " N*m" : std::string("no data")),
           {legend_x, legend_y + 64}, 0.4, Ok(tau) ? kDim : kNoDataColor);
  }

  /// Ellipse centred at c with semi-axes (a, b) [px], major axis at elevation
  /// e_img [rad] in the image (counter-clockwise on screen, image y down).
  static void DrawEllipse(cv::Mat& roi, cv::Point2d c, double a, double b, double e_img,
                          const cv::Scalar& color, int thickness) {
    // cv::ellipse's angle turns +x toward +y (down), i.e. clockwise on screen.
    if (!Ok(a) || !Ok(b) || !Ok(e_img) || !Ok(c.x) || !Ok(c.y) || a > 1e5 || b > 1e5) return;
    const cv::RotatedRect box(cv::Point2f(static_cast<float>(c.x), static_cast<float>(c.y)),
                              cv::Size2f(static_cast<float>(2.0 * a), static_cast<float>(2.0 * b)),
                              static_cast<float>(-e_img * kRadToDeg));
    cv::ellipse(roi, box, color, thickness, cv::LINE_AA);
  }

  // ---- sigma gauge and timeline ---------------------------------------------
  void SigmaPanel() {
    const cv::Rect& r = layout_.sigma_panel;
    PanelFrame(r, "traction index (paper eq. 12)");
    // Gauge: sigma_c on its fixed range [0, 1.5] (three unit directions in 2-D).
    const int gx = r.x + 12;
    const int gy = r.y + 58;
    const int gw = 230;
    const double sc = s_.has_state ? s_.sigma_c : kNoData;
    Text("sigma_c (contact directions)", {gx, gy - 14}, 0.42, kDim);
    cv::rectangle(img_, cv::Rect(gx, gy, gw, 22), cv::Scalar(60, 60, 60), cv::FILLED);
    if (Ok(sc)) {
      const double f = std::clamp(sc / 1.5, 0.0, 1.0);
      const cv::Scalar col = sc < 0.2 ? kBad : sc < 0.5 ? kWarn : kGood;
      cv::rectangle(img_, cv::Rect(gx, gy, static_cast<int>(std::lround(f * gw)), 22), col,
                    cv::FILLED);
    }
    cv::rectangle(img_, cv::Rect(gx, gy, gw, 22), kBorder, 1);
    for (int k = 0; k <= 3; ++k) {
      const int x = gx + k * gw / 3;
      cv::line(img_, {x, gy + 22}, {x, gy + 28}, kDim, 1);
      Text(Num(0.5 * k, 1), {x - 8, gy + 42}, 0.35, kDim);
    }
    Value("sigma_c", sc, 3, "", {gx + gw + 8, gy + 17}, 0.5);
    Text("sigma (physical)", {gx, gy + 70}, 0.42, kDim);
    const double sg = s_.has_state ? s_.sigma : kNoData;
    if (Ok(sg)) {
      Text(Sci(sg) + " " + o_.sigma_unit, {gx, gy + 92}, 0.55, kSigma, 1);
    } else {
      MarkNoData("sigma");
      Text("no data", {gx, gy + 92}, 0.55, kNoDataColor);
    }
    Text("climb margin (>= 1 climbable)", {gx, gy + 118}, 0.42, kDim);
    const double cm = s_.has_state ? s_.climb_margin : kNoData;
    const double step = s_.has_state ? s_.climb_step_height_m : kNoData;
    if (Ok(cm)) {
      std::string t = Num(cm, 2);
      if (Ok(step)) t += "  (step " + Num(step, 2) + " m)";
      Text(t, {gx, gy + 140}, 0.5, cm >= 1.0 ? kGood : kBad);
    } else {
      MarkNoData("climb_margin");
      Text("no data", {gx, gy + 140}, 0.5, kNoDataColor);
    }
    Timeline({r.x + 330, r.y + 34, r.width - 390, r.height - 70});
  }

  void Timeline(const cv::Rect& plot) {
    cv::rectangle(img_, plot, cv::Scalar(28, 28, 28), cv::FILLED);
    cv::rectangle(img_, plot, kBorder, 1);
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
      cv::line(img_, {plot.x, y}, {plot.x + plot.width, y}, cv::Scalar(50, 50, 50), 1);
      Text(Num(0.5 * k, 1), {plot.x - 28, y + 4}, 0.35, kSigmaC);
      Text(Sci(sigma_full * k / 3.0), {plot.x + plot.width + 4, y + 4}, 0.35, kSigma);
    }
    const double t_step = NiceCeil(window / 6.0);  // at most ~6 time ticks
    for (int k = 0; k <= 12; ++k) {
      const double t = k * t_step;
      if (t > window + 1e-9) break;
      const int x = plot.x + plot.width - static_cast<int>(std::lround(t / window * plot.width));
      cv::line(img_, {x, plot.y + plot.height}, {x, plot.y + plot.height + 5}, kDim, 1);
      Text(t == 0.0 ? "0" : Num(-t, 0), {x - 8, plot.y + plot.height + 18}, 0.35, kDim);
    }
    Text("t - now [s]", {plot.x + plot.width / 2 - 35, plot.y + plot.height + 32}, 0.38, kDim);
    Text("sigma_c [-] (left)", {plot.x, plot.y - 6}, 0.38, kSigmaC);
    Text("sigma [" + o_.sigma_unit + "] (right)", {plot.x + plot.width - 150, plot.y - 6}, 0.38, kSigma);
    if (!have) {
      MarkNoData("history");
      Text("no data", {plot.x + plot.width / 2 - 40, plot.y + plot.height / 2 + 8}, 0.7, kNoDataColor, 2);
      return;
    }
    auto x_of = [&](double t) { return plot.x + plot.width - (t_now - t) / window * plot.width; };
    auto plot_series = [&](auto value_of, double full, const cv::Scalar& color) {
      std::vector<cv::Point> run;
      run.reserve(h->size());
      auto flush = [&] {
        if (run.size() >= 2) cv::polylines(img_, run, false, color, 1, cv::LINE_AA);
        if (run.size() == 1) cv::circle(img_, run[0], 1, color, cv::FILLED);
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

  // ---- twist -----------------------------------------------------------------
  void TwistPanel() {
    const cv::Rect& r = layout_.twist_panel;
    PanelFrame(r, "body twist V_WB_B");
    const int x0 = r.x + 8;
    Text("cmd", {x0 + 100, r.y + 40}, 0.42, kCmd);
    Text("limited", {x0 + 160, r.y + 40}, 0.42, kLim);
    Text("measured", {x0 + 232, r.y + 40}, 0.42, kMeas);
    if (!s_.has_state) {
      NoDataPanel(r, "twist");
      return;
    }
    struct Row {
      const char* name;
      const char* unit;
      double TwistView::*field;
      double limit;
    };
    const double lin_x = d_.max_linear_mps[0];
    const double lin_z = d_.max_linear_mps[2];
    const double ang_y = d_.max_angular_radps[1];
    const double ang_z = d_.max_angular_radps[2];
    const Row rows[4] = {{"vx", "m/s", &TwistView::vx_mps, lin_x},
                         {"vz", "m/s", &TwistView::vz_mps, lin_z},
                         {"wy", "rad/s", &TwistView::wy_radps, ang_y},
                         {"wz", "rad/s", &TwistView::wz_radps, ang_z}};
    const int bar_x = r.x + 306;
    const int bar_w = 130;
    for (int i = 0; i < 4; ++i) {
      const Row& row = rows[i];
      const int y = r.y + 66 + i * 30;
      Text(std::string(row.name) + " [" + row.unit + "]", {x0, y}, 0.45, kText);
      const double v[3] = {s_.commanded.*row.field, s_.limited.*row.field, s_.measured.*row.field};
      const cv::Scalar col[3] = {kCmd, kLim, kMeas};
      static constexpr const char* kLabels[4][3] = {
          {"commanded.vx", "limited.vx", "measured.vx"},
          {"commanded.vz", "limited.vz", "measured.vz"},
          {"commanded.wy", "limited.wy", "measured.wy"},
          {"commanded.wz", "limited.wz", "measured.wz"}};
      double full = Ok(row.limit) && row.limit > 0.0 ? row.limit : 0.0;
      if (full == 0.0) {
        for (double x : v) full = std::max(full, Ok(x) ? std::abs(x) : 0.0);
        full = NiceCeil(std::max(full, 0.1));
      }
      const int cxb = bar_x + bar_w / 2;
      cv::rectangle(img_, cv::Rect(bar_x, y - 14, bar_w, 20), cv::Scalar(28, 28, 28), cv::FILLED);
      cv::line(img_, {cxb, y - 16}, {cxb, y + 8}, kDim, 1);
      for (int k = 0; k < 3; ++k) {
        Value(kLabels[i][k], v[k], 3, "", {x0 + 100 + k * 70, y}, 0.42, col[k], true);
        if (!Ok(v[k])) continue;
        const double f = std::clamp(v[k] / full, -1.0, 1.0);
        const int len = static_cast<int>(std::lround(f * bar_w / 2));
        const int yy = y - 12 + k * 6;
        cv::rectangle(img_, cv::Point(std::min(cxb, cxb + len), yy),
                      cv::Point(std::max(cxb, cxb + len), yy + 4), col[k], cv::FILLED);
      }
      Text("+/-" + Num(full, full < 1.0 ? 2 : 1), {bar_x + bar_w + 6, y}, 0.36, kDim);
    }
    const int y = r.y + r.height - 10;
    Text("saturation", {x0, y}, 0.42, kDim);
    Value("saturation_scale", s_.saturation_scale, 2, "", {x0 + 85, y}, 0.42,
          Ok(s_.saturation_scale) && s_.saturation_scale < 1.0 ? kWarn : kText);
    Text("slip residual", {x0 + 160, y}, 0.42, kDim);
    Value("slip_residual", s_.slip_residual_mps, 3, "m/s", {x0 + 270, y}, 0.42);
    if (!Ok(lin_x)) Text("(bar scale: auto)", {x0 + 380, y}, 0.35, kDim);
  }

  // ---- wheel rates -----------------------------------------------------------
  void WheelPanel() {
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
    static constexpr const char* kMeasLabels[6] = {
        "wheel_rate_measured[0]", "wheel_rate_measured[1]", "wheel_rate_measured[2]",
        "wheel_rate_measured[3]", "wheel_rate_measured[4]", "wheel_rate_measured[5]"};
    auto x_of = [&](double v) {
      return cxb + static_cast<int>(std::lround(std::clamp(v / full, -1.0, 1.0) * bw / 2));
    };
    const int top = r.y + 30;
    const int row_h = 21;
    for (std::size_t i = 0; i < 6; ++i) {
      const int y = top + static_cast<int>(i) * row_h;
      Text(kNames[i], {r.x + 10, y + 14}, 0.42, kText);
      cv::rectangle(img_, cv::Rect(bx, y, bw, row_h - 4), cv::Scalar(28, 28, 28), cv::FILLED);
      const double cmd = s_.wheel_rate_command_radps[i];
      const double meas = s_.wheel_rate_measured_radps[i];
      if (Ok(meas)) {
        const int xm = x_of(meas);
        cv::rectangle(img_, cv::Point(std::min(cxb, xm), y + 3), cv::Point(std::max(cxb, xm), y + row_h - 7),
                      has_limit && std::abs(meas) > limit ? kBad : kMeas, cv::FILLED);
      }
      if (Ok(cmd)) {
        const int xc = x_of(cmd);
        cv::rectangle(img_, cv::Point(std::min(cxb, xc), y + 1), cv::Point(std::max(cxb, xc), y + row_h - 5),
                      kCmd, 1);
      }
      Value(kCmdLabels[i], cmd, 2, "", {bx + bw + 10, y + 14}, 0.4, kCmd, true);
      Value(kMeasLabels[i], meas, 2, "", {bx + bw + 80, y + 14}, 0.4, kMeas, true);
    }
    const int bottom = top + 6 * row_h - 4;
    cv::line(img_, {cxb, top - 2}, {cxb, bottom + 2}, kDim, 1);
    if (has_limit) {
      for (double v : {-limit, limit}) {
        const int x = x_of(v);
        cv::line(img_, {x, top - 4}, {x, bottom + 4}, kBad, 2);
      }
      Text(SignedNum(-limit, 1), {x_of(-limit) - 18, bottom + 18}, 0.36, kBad);
      Text(SignedNum(limit, 1), {x_of(limit) - 18, bottom + 18}, 0.36, kBad);
      Text("outline = command, bar = measured", {cxb - 110, bottom + 18}, 0.36, kDim);
    } else {
      Text("limit: no data (scale " + SignedNum(full, 1) + ")", {bx, bottom + 18}, 0.36, kNoDataColor);
    }
    Text("cmd", {bx + bw + 16, r.y + 18}, 0.4, kCmd);
    Text("meas", {bx + bw + 84, r.y + 18}, 0.4, kMeas);
  }

  // ---- estimator -------------------------------------------------------------
  void EstimatorPanel() {
    const cv::Rect& r = layout_.estimator_panel;
    PanelFrame(r, "passive joints: estimate +/- 1 sigma [deg]");
    if (!s_.has_state) {
      NoDataPanel(r, "estimator");
      return;
    }
    const int x0 = r.x + 8;
    Text("alpha", {x0 + 70, r.y + 38}, 0.42, kDim);
    Text("beta", {x0 + 200, r.y + 38}, 0.42, kDim);
    Text("gamma", {x0 + 330, r.y + 38}, 0.42, kDim);
    Text("contact", {x0 + 430, r.y + 38}, 0.42, kDim);
    const EndPodView* pods[2] = {&s_.front, &s_.rear};
    static constexpr const char* kLabels[2][6] = {
        {"front.alpha", "front.alpha_sigma", "front.beta", "front.beta_sigma", "front.gamma",
         "front.contact"},
        {"rear.alpha", "rear.alpha_sigma", "rear.beta", "rear.beta_sigma", "rear.gamma",
         "rear.contact"}};
    for (int i = 0; i < 2; ++i) {
      const EndPodView& p = *pods[i];
      const int y = r.y + 58 + i * 20;
      Text(i == 0 ? "front" : "rear", {x0, y}, 0.42, kText);
      auto pm = [&](int col, double v, double sd, const char* lv, const char* ls) {
        const int x = x0 + 70 + col * 130;
        if (!Ok(v)) {
          MarkNoData(lv);
          Text("no data", {x, y}, 0.42, kNoDataColor);
          return;
        }
        std::string t = SignedNum(v * kRadToDeg, 1);
        if (Ok(sd)) {
          t += " +/- " + Num(sd * kRadToDeg, 2);
        } else {
          MarkNoData(ls);
          t += " +/- ?";
        }
        Text(t, {x, y}, 0.42, Ok(sd) && sd * kRadToDeg > 3.0 ? kWarn : kText);
      };
      pm(0, p.alpha_rad, p.alpha_sigma_rad, kLabels[i][0], kLabels[i][1]);
      pm(1, p.beta_rad, p.beta_sigma_rad, kLabels[i][2], kLabels[i][3]);
      Value(kLabels[i][4], Ok(p.gamma_rad) ? p.gamma_rad * kRadToDeg : kNoData, 1, "",
            {x0 + 330, y}, 0.42, kText, true);
      if (p.has_contact) {
        Text(p.in_contact ? "yes" : "NO", {x0 + 440, y}, 0.42, p.in_contact ? kGood : kWarn);
      } else {
        MarkNoData(kLabels[i][5]);
        Text("no data", {x0 + 430, y}, 0.42, kNoDataColor);
      }
    }
    const int y = r.y + r.height - 12;
    Text("gamma0", {x0, y}, 0.42, kDim);
    Value("gamma0", Ok(s_.gamma0_rad) ? s_.gamma0_rad * kRadToDeg : kNoData, 1, "deg",
          {x0 + 62, y}, 0.42, kText, true);
    Text("|B|min", {x0 + 160, y}, 0.42, kDim);
    Value("b_min_abs", s_.b_min_abs, 3, "", {x0 + 215, y}, 0.42);
    Text("cond(D)", {x0 + 285, y}, 0.42, kDim);
    Value("d_condition", s_.d_condition, 1, "", {x0 + 350, y}, 0.42);
    if (s_.singular) Text("SINGULAR", {x0 + 410, y}, 0.45, kBad, 1);
  }

  // ---- link health -----------------------------------------------------------
  void LinkPanel() {
    const cv::Rect& r = layout_.link_panel;
    PanelFrame(r, "link health");
    const int x0 = r.x + 8;
    const int xv = r.x + 130;
    const LinkHealth& l = in_.link;
    int y = r.y + 40;
    Text("command age", {x0, y}, 0.42, kDim);
    const double age = s_.has_state ? s_.command_age_s : kNoData;
    const double timeout = d_.cmd_timeout_s;
    if (Ok(age) && age < 0.0) {
      Text("never received", {xv, y}, 0.42, kWarn);
    } else if (Ok(age)) {
      const cv::Scalar col = Ok(timeout) ? (age > timeout ? kBad : age > 0.5 * timeout ? kWarn : kGood) : kText;
      std::string t = Num(age * 1e3, 0) + " ms";
      if (Ok(timeout)) t += " (timeout " + Num(timeout * 1e3, 0) + " ms)";
      Text(t, {xv, y}, 0.42, col);
    } else {
      MarkNoData("command_age");
      Text("no data", {xv, y}, 0.42, kNoDataColor);
    }
    if (s_.has_state) {
      Text((s_.command_source.empty() ? std::string("no source") : s_.command_source) + "  seq " +
               std::to_string(s_.last_command_seq),
           {xv + 230, y}, 0.4, kDim);
    }
    y += 20;
    Text("state rate", {x0, y}, 0.42, kDim);
    const double nominal = d_.state_rate_hz;
    const cv::Scalar rate_col = Ok(l.state_rate_hz) && Ok(nominal)
                                    ? (l.state_rate_hz < 0.8 * nominal ? kWarn : kGood)
                                    : kText;
    Value("state_rate", l.state_rate_hz, 1, "Hz", {xv, y}, 0.42, rate_col);
    if (Ok(nominal)) Text("(nominal " + Num(nominal, 0) + ")", {xv + 80, y}, 0.4, kDim);
    Text("latency", {xv + 190, y}, 0.42, kDim);
    Value("state_latency", Ok(l.state_latency_s) ? l.state_latency_s * 1e3 : kNoData, 1, "ms",
          {xv + 255, y}, 0.42);
    y += 20;
    Text("state age", {x0, y}, 0.42, kDim);
    Value("state_age", Ok(l.state_age_s) ? l.state_age_s * 1e3 : kNoData, 0, "ms", {xv, y}, 0.42,
          Ok(l.state_age_s) && l.state_age_s > 0.5 ? kBad : kText);
    Text("e-stop", {xv + 190, y}, 0.42, kDim);
    if (s_.has_state) {
      Text(s_.estop_latched ? "LATCHED" : "clear", {xv + 255, y}, 0.42, s_.estop_latched ? kBad : kGood);
    } else {
      Text("no data", {xv + 255, y}, 0.42, kNoDataColor);
    }
    y += 20;
    Text("operator", {x0, y}, 0.42, kDim);
    std::string op = l.input_source.empty() ? std::string("-") : l.input_source;
    if (!l.input_detail.empty()) op += ": " + l.input_detail;
    if (op.size() > 34) op = op.substr(0, 31) + "...";
    Text(op, {xv, y}, 0.42, kText);
    Text("sent " + std::to_string(l.commands_sent) +
             (Ok(l.command_rate_hz) ? " @ " + Num(l.command_rate_hz, 1) + " Hz" : std::string()),
         {xv + 250, y}, 0.36, kDim);
    y += 20;
    Text("vehicle loop", {x0, y}, 0.42, kDim);
    const DiagnosticsView& dg = in_.diagnostics;
    if (dg.has_diagnostics) {
      std::string t = (Ok(dg.loop_rate_hz) ? Num(dg.loop_rate_hz, 0) + " Hz" : std::string("? Hz")) +
                      "  p99 " +
                      (Ok(dg.compute_p99_s) ? Num(dg.compute_p99_s * 1e3, 2) + " ms" : std::string("?")) +
                      "  missed " + std::to_string(dg.missed_deadlines) + "  watchdog " +
                      std::to_string(dg.watchdog_trips) + "  rej " + std::to_string(dg.rejected_total);
      Text(t, {xv, y}, 0.38, dg.missed_deadlines > 0 ? kWarn : kText);
    } else {
      MarkNoData("diagnostics");
      Text("no data", {xv, y}, 0.42, kNoDataColor);
    }
  }

  const DashboardOptions& o_;
  const DashboardInput& in_;
  const VehicleView& s_;
  const DescriptionView& d_;
  cv::Mat& img_;
  Layout& layout_;
  std::vector<std::string>& no_data_;
};

DashboardRenderer::DashboardRenderer(DashboardOptions options)
    : options_(std::move(options)), canvas_(kHeight, kWidth, CV_8UC3) {
  no_data_.reserve(64);
}

const cv::Mat& DashboardRenderer::Render(const DashboardInput& input) {
  no_data_.clear();
  try {
    Frame frame(options_, input, canvas_, layout_, no_data_);
    frame.Draw();
  } catch (const std::exception& e) {
    // Last line of defence: inputs are validated field by field, but a frame
    // must never take the operator down. Show the failure instead.
    canvas_.setTo(colors::kBackground);
    no_data_.assign(1, "render_error");
    cv::putText(canvas_, std::string("render error: ") + e.what(), {20, 360}, kFont, 0.5,
                kNoDataColor, 1, cv::LINE_AA);
  }
  return canvas_;
}

}  // namespace rover::dashboard
