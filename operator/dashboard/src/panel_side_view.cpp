// The side view: terrain, the rover in x-z of W, contact directions, and the
// traction ellipse overlay around the body origin O.
#include "frame.hpp"
#include "rover/model/screws.hpp"

namespace rover::dashboard {
namespace {
constexpr double kContactArrowM = 0.22;       ///< length of a contact direction arrow [m]
constexpr double kBandMaxHalfAngleRad = 1.0;  ///< wider 1-sigma bands are drawn at this (57 deg)
constexpr int kBandArcPoints = 17;            ///< polygon points on the band's arc
}  // namespace

/// The 1-sigma band of a contact direction: a wedge from the contact point G
/// over elevations elev_b +/- gamma sigma, orange when the pod slips. Records
/// the half angle drawn in layout_.gamma_band_half_angle_rad (0 = none).
template <typename B2PFn>
void DashboardRenderer::Frame::GammaBand(cv::Mat& roi, Raster& rr, int wire_pod, P2 g_b, double elev_b,
                                         const B2PFn& b2p) {
  if (!s_.has_state) return;
  const auto& c = s_.confidence;
  const double sigma = c.gamma_sigma_rad[static_cast<std::size_t>(wire_pod)];
  if (!Ok(sigma) || sigma <= 0.0) return;
  const double half = std::min(sigma, kBandMaxHalfAngleRad);
  layout_.gamma_band_half_angle_rad[static_cast<std::size_t>(wire_pod)] = half;
  cv::Point pts[kBandArcPoints + 1];
  const cv::Point2d apex = b2p(g_b);
  pts[0] = Pt(apex.x, apex.y);
  for (int k = 0; k < kBandArcPoints; ++k) {
    const double e = elev_b - half + 2.0 * half * k / (kBandArcPoints - 1);
    const cv::Point2d q = b2p(P2{g_b.x + kContactArrowM * std::cos(e), g_b.z + kContactArrowM * std::sin(e)});
    pts[k + 1] = Pt(q.x, q.y);
  }
  const bool slipping = c.pod_slipping[static_cast<std::size_t>(wire_pod)];
  rr.FillPolygon(pts, kBandArcPoints + 1, slipping ? kBandSlipping : kBand);
  if (slipping && Ok(c.pod_slip_mps[static_cast<std::size_t>(wire_pod)])) {
    TextBuf t("SLIP ");
    t.Signed(c.pod_slip_mps[static_cast<std::size_t>(wire_pod)], 2) << " m/s";
    TextIn(roi, t, Pt(apex.x - 40, apex.y + 16), 0.38, kWarn);
  }
}

SideGeometry DashboardRenderer::Frame::ResolveGeometry() {
  SideGeometry g;  // MODEL.md default geometry unless the description says otherwise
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

void DashboardRenderer::Frame::SideView() {
  const cv::Rect& r = layout_.side_view;
  PanelFrame(r, "side view (x-z of W)");
  cv::Mat roi = img_(r);
  Raster rr(roi, scratch_.raster);
  const double ppm = o_.side_view_px_per_m;
  layout_.px_per_meter = ppm;
  const SideGeometry g = ResolveGeometry();
  if (!d_.has_description) {
    MarkNoData("description");
    TextIn(roi, "no description: default geometry", {300, 38}, 0.42, kNoDataColor);
  }

  const bool has_pos = s_.has_state && Ok(s_.position_w_m.x) && Ok(s_.position_w_m.z);
  double pitch = s_.has_state ? BodyPitchRad(s_.orientation_wb) : kNoData;
  if (!Ok(pitch)) {
    MarkNoData("orientation");
    pitch = 0.0;
  }
  layout_.body_pitch_rad = pitch;
  const SideCamera cam{has_pos ? s_.position_w_m.x : 0.0,
                       has_pos ? s_.position_w_m.z : 0.12,
                       pitch,
                       r.width * 0.42,
                       r.height * 0.66,  // low enough that the pods' labels clear the legend
                       ppm};

  SideTerrain(roi, rr, cam, has_pos);
  SideScale(roi, rr, cam, has_pos);
  SideRover(roi, rr, cam, g);
  // B axes at O: x_B (red), z_B (blue).
  const cv::Point2d o = cam.B2P({0.0, 0.0});
  const cv::Point2d xb = cam.B2P({0.12, 0.0});
  const cv::Point2d zb = cam.B2P({0.0, 0.12});
  rr.Arrow(Pt(o.x, o.y), Pt(xb.x, xb.y), 2.0, cv::Scalar(60, 60, 255), 0.3);
  rr.Arrow(Pt(o.x, o.y), Pt(zb.x, zb.y), 2.0, cv::Scalar(255, 120, 60), 0.3);
  EllipseOverlay(roi, rr, cam.B2P({0.0, 0.0}), pitch);
  TextBuf pitch_text("body pitch ");
  if (s_.has_state && Ok(BodyPitchRad(s_.orientation_wb))) {
    pitch_text.Signed(pitch * kRadToDeg, 1) << " deg (+ nose down)";
  } else {
    pitch_text << "no data (drawn level)";
  }
  TextIn(roi, pitch_text, {r.width - 300, 20}, 0.42, kText);
}

/// The terrain profile (world frame), when known and the rover's position is known.
void DashboardRenderer::Frame::SideTerrain(cv::Mat& roi, Raster& rr, const SideCamera& cam, bool has_pos) {
  const cv::Rect& r = layout_.side_view;
  const bool terrain_known = d_.terrain_x_m.size() >= 2 && d_.terrain_x_m.size() == d_.terrain_z_m.size();
  if (!terrain_known || !has_pos) {
    TextIn(roi, "terrain: unknown", {8, r.height - 30}, 0.42, kDim);
    return;
  }
  // Reused buffers: no allocation once they have grown to the profile's size.
  std::vector<cv::Point>& poly = scratch_.terrain_px;
  poly.clear();
  const double x_min = cam.X - cam.cx / cam.ppm - 1.0;
  const double x_max = cam.X + (r.width - cam.cx) / cam.ppm + 1.0;
  // Clip each segment to the visible x range (interpolating z), so long
  // segments that start off-screen still draw.
  auto add = [&](double x, double z) {
    const cv::Point2d p = cam.W2P({x, z});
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
      if (xa < x_min) {
        za += slope * (x_min - xa);
        xa = x_min;
      }
      if (xb > x_max) {
        zb -= slope * (xb - x_max);
        xb = x_max;
      }
    }
    add(xa, za);
    add(xb, zb);
  }
  if (poly.size() >= 2) {
    std::vector<cv::Point>& fill = scratch_.terrain_fill_px;
    fill.assign(poly.begin(), poly.end());
    fill.push_back({poly.back().x, r.height});
    fill.push_back({poly.front().x, r.height});
    rr.FillPolygon(fill.data(), static_cast<int>(fill.size()), kTerrainFill);
    rr.Polyline(poly.data(), static_cast<int>(poly.size()), false, 2.0, kTerrainLine);
  }
  TextBuf t("terrain: ");
  t << (d_.terrain_name.empty() ? std::string_view("profile") : std::string_view(d_.terrain_name));
  TextIn(roi, t, {8, r.height - 30}, 0.42, kDim);
}

/// World x ticks every 0.5 m along the bottom, and a 0.5 m scale bar.
void DashboardRenderer::Frame::SideScale(cv::Mat& roi, Raster& rr, const SideCamera& cam, bool has_pos) {
  const cv::Rect& r = layout_.side_view;
  const double x0 = cam.X - cam.cx / cam.ppm;
  const double x1 = cam.X + (r.width - cam.cx) / cam.ppm;
  // Integer loop: with an absurd X (1e300) "x += 0.5" would never advance.
  const double first = std::ceil(x0 / 0.5) * 0.5;
  for (int k = 0; k < 64; ++k) {
    const double x = first + 0.5 * k;
    if (!(x <= x1)) break;
    const int px = static_cast<int>(std::lround(cam.cx + (x - cam.X) * cam.ppm));
    rr.FillRect(cv::Point(px, r.height - 12), cv::Point(px, r.height - 4), kDim);
    if (px > 30 && px < r.width - 60) {
      TextIn(roi, TextBuf().Fixed(x, 1), {px - 12, r.height - 15}, 0.35, kDim);
    }
  }
  TextIn(roi, has_pos ? "x_W [m]" : "x_W [m] (position: no data)", {r.width - 220, r.height - 30}, 0.4,
         has_pos ? kDim : kNoDataColor);
  if (!has_pos) MarkNoData("position");
  const int bar = static_cast<int>(std::lround(0.5 * cam.ppm));
  const int y0 = static_cast<int>(std::lround(0.44 * r.height));  // below the legend, above the labels
  rr.Line(cv::Point2d(14, y0), cv::Point2d(14, y0 + bar), 2.0, kText, false);
  rr.FillRect(cv::Point(10, y0), cv::Point(18, y0), kText);
  rr.FillRect(cv::Point(10, y0 + bar), cv::Point(18, y0 + bar), kText);
  TextIn(roi, "0.5 m", {22, y0 + bar / 2 + 5}, 0.42, kText);
}

void DashboardRenderer::Frame::SideWheel(Raster& rr, const SideCamera& cam, P2 c_b, double radius_px) {
  const cv::Point2d c = cam.B2P(c_b);
  const double radius = std::round(std::clamp(radius_px, 0.0, 1e5));
  rr.Disc(Pt(c.x, c.y), radius, kWheel);
  rr.Ring(Pt(c.x, c.y), radius, 2.0, kPod);
  rr.Disc(Pt(c.x, c.y), 4.0, kPod);
}

/// A pod's contact point G and traction direction x_K (elevation contact_elev_b
/// in B) with its 1-sigma band; dim when the pod is off the ground.
void DashboardRenderer::Frame::SideTraction(cv::Mat& roi, Raster& rr, const SideCamera& cam, double wheel_r_m,
                                            int wire_pod, P2 c_b, double contact_elev_b, bool in_contact,
                                            std::string_view label) {
  // x_K at elevation e in B; z_K = x_K rotated +90 deg; G = C - R z_K.
  const P2 xk{std::cos(contact_elev_b), std::sin(contact_elev_b)};
  const P2 zk{-xk.z, xk.x};
  const P2 g_b{c_b.x - wheel_r_m * zk.x, c_b.z - wheel_r_m * zk.z};
  const cv::Point2d gp = cam.B2P(g_b);
  const cv::Point2d tip = cam.B2P({g_b.x + kContactArrowM * xk.x, g_b.z + kContactArrowM * xk.z});
  GammaBand(roi, rr, wire_pod, g_b, contact_elev_b, [&cam](P2 b) { return cam.B2P(b); });
  const cv::Scalar col = in_contact ? kTraction : kDim;
  rr.Disc(Pt(gp.x, gp.y), 4.0, col);
  rr.Arrow(Pt(gp.x, gp.y), Pt(tip.x, tip.y), 2.0, col, 0.25);
  TextIn(roi, label, Pt(tip.x + 4, tip.y + 4), 0.38, col);
}

/// The rover: central body, three pods, wheels, joints, traction directions.
void DashboardRenderer::Frame::SideRover(cv::Mat& roi, Raster& rr, const SideCamera& cam,
                                         const SideGeometry& g) {
  const double alpha[2] = {s_.has_state ? s_.front.alpha_rad : kNoData,
                           s_.has_state ? s_.rear.alpha_rad : kNoData};
  const double beta[2] = {s_.has_state ? s_.front.beta_rad : kNoData,
                          s_.has_state ? s_.rear.beta_rad : kNoData};
  const double R_px = g.R * cam.ppm;

  // Central pod (pod 0): wheel at C0, contact angle gamma0.
  SideWheel(rr, cam, g.C0, R_px);
  // End pods: C_j = J_j + R_BP(alpha_j, beta_j) p_JC (sagittal projection).
  P2 C[2];
  bool pod_known[2];
  for (int i = 0; i < 2; ++i) {
    pod_known[i] = Ok(alpha[i]);
    const double a = pod_known[i] ? alpha[i] : 0.0;
    const double b = Ok(beta[i]) ? beta[i] : 0.0;
    // The model's R_BP on p_JC = (x, 0, z), seen from the side.
    const Eigen::Vector3d jc_b = model::PodRotation({a, b, 0.0}) * Eigen::Vector3d(g.JC[i].x, 0.0, g.JC[i].z);
    C[i] = {g.J[i].x + jc_b.x(), g.J[i].z + jc_b.z()};
    const cv::Point2d jp = cam.B2P(g.J[i]);
    const cv::Point2d cp = cam.B2P(C[i]);
    rr.Line(Pt(jp.x, jp.y), Pt(cp.x, cp.y), 7.0, pod_known[i] ? kPod : kNoDataColor);
    SideWheel(rr, cam, C[i], R_px);
  }
  // Body bracket from O up to the body, and the joints at J.
  const cv::Point2d o = cam.B2P({0.0, 0.0});
  const cv::Point2d top = cam.B2P({0.0, 0.20});
  rr.Line(Pt(o.x, o.y), Pt(top.x, top.y), 6.0, kRoverBody);
  const cv::Point2d c0 = cam.B2P(g.C0);
  rr.Line(Pt(o.x, o.y), Pt(c0.x, c0.y), 4.0, kPod);
  // Central body outline on top of the wheels (it sits between them in y).
  static constexpr P2 kBodyOutline[4] = {{-0.30, 0.20}, {0.30, 0.20}, {0.30, 0.40}, {-0.30, 0.40}};
  cv::Point body_px[4];
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d q = cam.B2P(kBodyOutline[k]);
    body_px[k] = Pt(q.x, q.y);
  }
  rr.Polyline(body_px, 4, true, 2.0, kRoverBody);

  for (int i = 0; i < 2; ++i) SideEndPodLabels(roi, rr, cam, g, i, C[i], pod_known[i], alpha[i]);
  const bool known = s_.has_state && Ok(s_.gamma0_rad);
  const double elev_b = known ? -s_.gamma0_rad : 0.0;
  TextBuf label;
  if (known) label.Signed((elev_b - cam.pitch) * kRadToDeg, 0) << " deg";
  if (known) SideTraction(roi, rr, cam, g.R, 1, g.C0, elev_b, true, TextBuf("x_K0 ") << label.view());
  if (!known) MarkNoData("gamma0");
}

/// End pod i (0 front, 1 rear): its joint, its alpha label and its traction
/// direction, or "no data" where the estimate has none.
void DashboardRenderer::Frame::SideEndPodLabels(cv::Mat& roi, Raster& rr, const SideCamera& cam,
                                                const SideGeometry& g, int i, P2 c_b, bool pod_known,
                                                double alpha) {
  static constexpr const char* kPodNames[2] = {"front", "rear"};
  const EndPodView& pod = i == 0 ? s_.front : s_.rear;
  const double gamma = s_.has_state ? pod.gamma_rad : kNoData;
  const double R_px = g.R * cam.ppm;
  const cv::Point2d jp = cam.B2P(g.J[i]);
  rr.Ring(Pt(jp.x, jp.y), 6.0, 2.0, kJoint);
  const cv::Point2d cp = cam.B2P(c_b);
  const int lx = static_cast<int>(std::lround(cp.x)) + (i == 0 ? -20 : -110);
  const int ly = static_cast<int>(std::lround(cp.y - R_px - 12));
  TextBuf label(i == 0 ? "alpha1 " : "alpha2 ");
  if (pod_known) {
    label.Signed(alpha * kRadToDeg, 1) << " deg";
    TextIn(roi, label, {lx, ly}, 0.42, kJoint);
  } else {
    MarkNoData(i == 0 ? "front.alpha" : "rear.alpha");
    label << "no data";
    TextIn(roi, label, {lx, ly}, 0.42, kNoDataColor);
  }
  const bool g_known = pod_known && Ok(gamma);
  const bool contact = !pod.has_contact || pod.in_contact;
  // Elevation of x_K in B: -(alpha + gamma) (rotations about y are nose-down).
  const double elev_b = g_known ? -(alpha + gamma) : 0.0;
  const double elev_w = elev_b - cam.pitch;
  if (g_known) {
    TextBuf traction_label;
    traction_label << "x_K" << (i == 0 ? "1 " : "2 ");
    traction_label.Signed(elev_w * kRadToDeg, 0) << " deg";
    SideTraction(roi, rr, cam, g.R, i == 0 ? 0 : 2, c_b, elev_b, contact, traction_label);
    return;
  }
  MarkNoData(i == 0 ? "front.gamma" : "rear.gamma");
  TextIn(roi, TextBuf(kPodNames[i]) << " contact: no data", Pt(cp.x - 60, cp.y + R_px + 18), 0.38,
         kNoDataColor);
}

void DashboardRenderer::Frame::EllipseOverlay(cv::Mat& roi, Raster& rr, cv::Point2d o_px, double pitch) {
  const cv::Rect& r = layout_.side_view;
  constexpr double kRadiusPx = 150.0;  // full-scale semi-axis on screen
  layout_.ellipse_center_px = {o_px.x + r.x, o_px.y + r.y};
  layout_.ellipse_overlay =
      cv::Rect(Pt(o_px.x + r.x - kRadiusPx - 4, o_px.y + r.y - kRadiusPx - 4),
               cv::Size(static_cast<int>(2 * kRadiusPx + 9), static_cast<int>(2 * kRadiusPx + 9))) &
      r;
  const TractionView& t = s_.traction;
  // Top left, clear of the overlay square (which starts 162 px right of the
  // panel edge) so the ellipse colors appear only in the ellipses there.
  const int legend_x = 60;
  int legend_y = 18;
  // Moment ellipsoid shadow on B's x-z plane (mx horizontal, mz vertical).
  const Ellipse2d m =
      s_.has_state ? ProjectEllipsoidToXZ(t.moment_semi_axes_nm, t.moment_axes_b) : Ellipse2d{};
  if (Ok(m.major) && m.major > 0.0 && Ok(m.minor) && Ok(m.angle_rad)) {
    const double full = NiceCeil(m.major);
    const double ppnm = kRadiusPx / full;  // full > 0 and finite: NiceCeil's contract
    layout_.px_per_newton_meter = ppnm;
    DrawEllipse(rr, o_px, m.major * ppnm, m.minor * ppnm, m.angle_rad - pitch, colors::kMomentEllipse, 1);
    const int bar = static_cast<int>(std::lround(0.5 * full * ppnm));
    rr.Line(cv::Point2d(legend_x, legend_y + 28), cv::Point2d(legend_x + bar, legend_y + 28), 2.0,
            colors::kMomentEllipse, false);
    TextIn(roi, TextBuf("moment (mx-mz) ").Sci(0.5 * full) << " N*m", {legend_x, legend_y + 22}, 0.4, kText);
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
    DrawEllipse(rr, o_px, a * ppn, b * ppn, phi - pitch, colors::kForceEllipse, 2);
    const int bar = static_cast<int>(std::lround(0.5 * full * ppn));
    rr.Line(cv::Point2d(legend_x, legend_y + 28), cv::Point2d(legend_x + bar, legend_y + 28), 2.0,
            colors::kForceEllipse, false);
    TextIn(roi, TextBuf("force (fx-fz) ").Sci(0.5 * full) << " N", {legend_x, legend_y + 22}, 0.4, kText);
    TextBuf axes("semi-axes ");
    axes.Fixed(a, 0) << " / ";
    axes.Fixed(b, 0) << " N, major at ";
    axes.Signed(phi * kRadToDeg, 0) << " deg in B";
    TextIn(roi, axes, {legend_x, legend_y + 46}, 0.4, kText);
  } else {
    MarkNoData("force_ellipse");
    TextIn(roi, "force ellipse: no data", {legend_x, legend_y + 22}, 0.4, kNoDataColor);
  }
  const double tau = s_.has_state ? t.wheel_torque_limit_nm : kNoData;
  TextBuf tau_text("tau_max ");
  if (Ok(tau)) {
    tau_text.Fixed(tau, 0) << " N*m";
  } else {
    tau_text << "no data";
  }
  TextIn(roi, tau_text, {legend_x, legend_y + 64}, 0.4, Ok(tau) ? kDim : kNoDataColor);
}

/// Ellipse centred at c with semi-axes (a, b) [px], major axis at elevation
/// e_img [rad] in the image (counter-clockwise on screen, image y down).
void DashboardRenderer::Frame::DrawEllipse(Raster& roi, cv::Point2d c, double a, double b, double e_img,
                                           const cv::Scalar& color, int thickness) {
  if (!Ok(a) || !Ok(b) || !Ok(e_img) || !Ok(c.x) || !Ok(c.y) || a > 1e5 || b > 1e5) return;
  roi.Ellipse(c, a, b, e_img, thickness, color);
}

}  // namespace rover::dashboard
