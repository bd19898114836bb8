#include "rover/dashboard/renderer.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "../src/glyphs.hpp"
#include "test_states.hpp"

namespace rover::dashboard {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

/// Pixels of the force ellipse color (within a small distance: anti-aliased
/// stroke centres are the exact color, the edge blends are excluded).
std::vector<cv::Point> ColorPixels(const cv::Mat& img, const cv::Rect& region, const cv::Scalar& color,
                                   double max_dist = 40.0) {
  std::vector<cv::Point> out;
  for (int y = region.y; y < region.y + region.height; ++y) {
    for (int x = region.x; x < region.x + region.width; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      const double d = std::sqrt(std::pow(p[0] - color[0], 2) + std::pow(p[1] - color[1], 2) +
                                 std::pow(p[2] - color[2], 2));
      if (d <= max_dist) out.push_back({x, y});
    }
  }
  return out;
}

struct EllipseCase {
  double major_n;
  double minor_n;
  double angle_deg;  // elevation of the major axis in B
  double pitch_deg;  // body pitch, + nose down
};

class ForceEllipseGeometry : public ::testing::TestWithParam<EllipseCase> {};

// The acceptance test of the overlay: the drawn ellipse's extent along its
// major and minor axes equals the state's semi-axes times px_per_newton.
TEST_P(ForceEllipseGeometry, DrawnExtentAndAxisRatioMatchSemiAxes) {
  const EllipseCase c = GetParam();
  History history;
  DashboardInput in = testing::StepClimbInput(history);
  in.state.traction.sagittal_semi_axes_n = {c.major_n, c.minor_n};
  in.state.traction.sagittal_major_angle_rad = c.angle_deg * kDeg;
  in.state.orientation_wb = testing::PitchQuat(c.pitch_deg * kDeg);
  DashboardRenderer renderer;
  const cv::Mat& img = renderer.Render(in);
  const Layout& L = renderer.layout();
  ASSERT_GT(L.px_per_newton, 0.0);
  EXPECT_NEAR(L.body_pitch_rad, c.pitch_deg * kDeg, 1e-9);
  // The full-scale semi-axis is 150 px at a 1-2-5 value >= the major axis.
  EXPECT_LE(c.major_n * L.px_per_newton, 150.0 + 1e-9);
  EXPECT_GE(c.major_n * L.px_per_newton, 60.0);

  const auto pixels = ColorPixels(img, L.ellipse_overlay, colors::kForceEllipse);
  ASSERT_GT(pixels.size(), 100u);
  // Major axis in the image: elevation (angle - pitch), image y points down.
  const double e = (c.angle_deg - c.pitch_deg) * kDeg;
  const cv::Point2d u(std::cos(e), -std::sin(e));
  const cv::Point2d v(std::sin(e), std::cos(e));
  double along_major = 0.0;
  double along_minor = 0.0;
  for (const cv::Point& p : pixels) {
    const cv::Point2d d(p.x - L.ellipse_center_px.x, p.y - L.ellipse_center_px.y);
    along_major = std::max(along_major, std::abs(d.dot(u)));
    along_minor = std::max(along_minor, std::abs(d.dot(v)));
  }
  const double a_px = c.major_n * L.px_per_newton;
  const double b_px = c.minor_n * L.px_per_newton;
  // Tolerance: the stroke is 2 px wide (its outer half adds ~1 px), plus pixel
  // rounding of the centre and the anti-aliasing color threshold: 3 px.
  EXPECT_NEAR(along_major, a_px, 3.0);
  EXPECT_NEAR(along_minor, b_px, 3.0);
  // Axis ratio, with the same 3 px allowance propagated.
  const double ratio_tol = 3.0 * (1.0 / b_px + a_px / (b_px * b_px));
  EXPECT_NEAR(along_major / along_minor, c.major_n / c.minor_n, ratio_tol);
}

INSTANTIATE_TEST_SUITE_P(Cases, ForceEllipseGeometry,
                         ::testing::Values(EllipseCase{380.0, 150.0, 25.0, 0.0},
                                           EllipseCase{380.0, 150.0, 25.0, -8.0},
                                           EllipseCase{200.0, 200.0, 0.0, 0.0},
                                           EllipseCase{90.0, 30.0, 90.0, 5.0},
                                           EllipseCase{1234.0, 700.0, -40.0, 0.0}));

TEST(ForceEllipseGeometry, ScaleIsTheNextOneTwoFiveValue) {
  History history;
  DashboardInput in = testing::StepClimbInput(history);
  DashboardRenderer renderer;
  in.state.traction.sagittal_semi_axes_n = {380.0, 150.0};
  renderer.Render(in);
  EXPECT_DOUBLE_EQ(renderer.layout().px_per_newton, 150.0 / 500.0);
  in.state.traction.sagittal_semi_axes_n = {200.0, 10.0};
  renderer.Render(in);
  EXPECT_DOUBLE_EQ(renderer.layout().px_per_newton, 150.0 / 200.0);
  // Moment ellipse of the sample: major 120 N*m -> full scale 200 N*m.
  EXPECT_DOUBLE_EQ(renderer.layout().px_per_newton_meter, 150.0 / 200.0);
  // The overlay is centred on O inside the side view.
  EXPECT_TRUE(renderer.layout().side_view.contains(
      cv::Point(static_cast<int>(renderer.layout().ellipse_center_px.x),
                static_cast<int>(renderer.layout().ellipse_center_px.y))));
}

TEST(ProjectEllipsoidToXZ, RotatedAboutYKeepsXZAxes) {
  // Axes = columns of Ry(20 deg): the y axis (70) projects to nothing, the
  // others stay in the x-z plane: semi-axes 120 and 30, major at -20 deg elevation.
  const double c = std::cos(20.0 * kDeg);
  const double s = std::sin(20.0 * kDeg);
  const Ellipse2d e = ProjectEllipsoidToXZ({120.0, 70.0, 30.0}, {c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c});
  EXPECT_NEAR(e.major, 120.0, 1e-9);
  EXPECT_NEAR(e.minor, 30.0, 1e-9);
  EXPECT_NEAR(e.angle_rad, -20.0 * kDeg, 1e-12);
}

TEST(ProjectEllipsoidToXZ, AxisAlongYProjectsToItsXZShadow) {
  // Semi-axes (100 along y, 50 along x, 20 along z): shadow is 50 x 20 at 0 deg.
  const Ellipse2d e = ProjectEllipsoidToXZ({100.0, 50.0, 20.0}, {0, 1, 0, 1, 0, 0, 0, 0, 1});
  EXPECT_NEAR(e.major, 50.0, 1e-9);
  EXPECT_NEAR(e.minor, 20.0, 1e-9);
  EXPECT_NEAR(e.angle_rad, 0.0, 1e-12);
  const Ellipse2d bad = ProjectEllipsoidToXZ({100.0, kNoData, 20.0}, {0, 1, 0, 1, 0, 0, 0, 0, 1});
  EXPECT_TRUE(std::isnan(bad.major));
}

TEST(BodyPitch, FromQuaternionNoseDownPositive) {
  EXPECT_NEAR(BodyPitchRad(testing::PitchQuat(0.3)), 0.3, 1e-12);
  EXPECT_NEAR(BodyPitchRad(testing::PitchQuat(-1.2)), -1.2, 1e-12);
  // Unnormalized quaternions are normalized first.
  Quat q = testing::PitchQuat(0.3);
  q = {2 * q.w, 2 * q.x, 2 * q.y, 2 * q.z};
  EXPECT_NEAR(BodyPitchRad(q), 0.3, 1e-12);
  // A yaw does not change the pitch of x_B in the x-z plane when pitch is 0.
  EXPECT_NEAR(BodyPitchRad({std::cos(0.4), 0.0, 0.0, std::sin(0.4)}), 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(BodyPitchRad({0, 0, 0, 0})));
  EXPECT_TRUE(std::isnan(BodyPitchRad(Quat{})));
}

class BannerColor : public ::testing::TestWithParam<Mode> {};

TEST_P(BannerColor, MatchesTheMode) {
  History history;
  DashboardInput in = testing::StepClimbInput(history);
  in.state.mode = GetParam();
  DashboardRenderer renderer;
  const cv::Mat& img = renderer.Render(in);
  const cv::Rect b = renderer.layout().banner;
  const cv::Scalar want = ModeColor(GetParam());
  // Corners and the gap between the mode text and the detail text hold no text.
  for (const cv::Point p : {cv::Point(b.x + 3, b.y + 3), cv::Point(b.x + b.width - 4, b.y + 3),
                            cv::Point(b.x + 3, b.y + b.height - 4), cv::Point(b.x + 380, b.y + 45)}) {
    const cv::Vec3b px = img.at<cv::Vec3b>(p);
    EXPECT_EQ(px[0], want[0]) << p;
    EXPECT_EQ(px[1], want[1]) << p;
    EXPECT_EQ(px[2], want[2]) << p;
  }
}

INSTANTIATE_TEST_SUITE_P(AllModes, BannerColor,
                         ::testing::Values(Mode::kDriving, Mode::kStopped, Mode::kStoppedNoCommand,
                                           Mode::kEstop, Mode::kDegraded, Mode::kStarting, Mode::kNoState));

TEST(BannerColor, ColorsAreTheDocumentedOnes) {
  // BGR: DRIVING green, STOPPED amber, ESTOP red, DEGRADED orange, STARTING grey.
  const cv::Scalar g = ModeColor(Mode::kDriving);
  EXPECT_GT(g[1], g[0] + 80);
  EXPECT_GT(g[1], g[2] + 80);
  const cv::Scalar red = ModeColor(Mode::kEstop);
  EXPECT_GT(red[2], red[1] + 120);
  EXPECT_EQ(ModeColor(Mode::kStopped), ModeColor(Mode::kStoppedNoCommand));
  const cv::Scalar amber = ModeColor(Mode::kStopped);
  const cv::Scalar orange = ModeColor(Mode::kDegraded);
  EXPECT_GT(amber[1], orange[1]);  // amber is yellower than orange
  EXPECT_EQ(ModeColor(Mode::kStarting), ModeColor(Mode::kNoState));
  EXPECT_NE(ModeColor(Mode::kStarting), amber);
}

TEST(BannerColor, NoStateIsGreyWhateverTheModeField) {
  DashboardInput in;
  in.state.mode = Mode::kDriving;  // stale value, but has_state = false
  DashboardRenderer renderer;
  const cv::Mat& img = renderer.Render(in);
  const cv::Vec3b px = img.at<cv::Vec3b>(3, 3);
  EXPECT_EQ(px[1], ModeColor(Mode::kNoState)[1]);
  EXPECT_EQ(ModeName(Mode::kNoState), "NO DATA");
}

double RegionDiff(const cv::Mat& a, const cv::Mat& b, const cv::Rect& r) {
  cv::Mat d;
  cv::absdiff(a(r), b(r), d);
  return cv::sum(d)[0] + cv::sum(d)[1] + cv::sum(d)[2];
}

TEST(NoData, EmptyInputRendersNoDataEverywhere) {
  DashboardRenderer renderer;
  cv::Mat img;
  ASSERT_NO_THROW(img = renderer.Render(DashboardInput{}).clone());
  EXPECT_EQ(img.cols, 1280);
  EXPECT_EQ(img.rows, 720);
  const auto& nd = renderer.no_data_fields();
  for (const char* f :
       {"state", "description", "force_ellipse", "moment_ellipse", "sigma", "sigma_c", "history", "twist",
        "wheel_rates", "estimator", "command_age", "state_rate", "diagnostics", "prediction"}) {
    EXPECT_TRUE(Contains(nd, f)) << f;
  }
  EXPECT_EQ(renderer.layout().px_per_newton, 0.0);
  EXPECT_TRUE(ColorPixels(img, renderer.layout().ellipse_overlay, colors::kForceEllipse).empty());
}

TEST(NoData, ValidSampleHasNoMissingFields) {
  History history;
  DashboardRenderer renderer;
  renderer.Render(testing::StepClimbInput(history));
  EXPECT_TRUE(renderer.no_data_fields().empty())
      << "first: " << (renderer.no_data_fields().empty() ? "" : renderer.no_data_fields()[0]);
}

TEST(NoData, NanEllipseIsNotDrawnAndSaysSo) {
  History history;
  const DashboardInput good = testing::StepClimbInput(history);
  DashboardRenderer renderer;
  const cv::Mat valid = renderer.Render(good).clone();
  DashboardInput bad = good;
  bad.state.traction.sagittal_semi_axes_n[1] = kNoData;
  bad.state.traction.moment_axes_b[4] = std::numeric_limits<double>::infinity();
  const cv::Mat img = renderer.Render(bad).clone();
  EXPECT_TRUE(Contains(renderer.no_data_fields(), "force_ellipse"));
  EXPECT_TRUE(Contains(renderer.no_data_fields(), "moment_ellipse"));
  EXPECT_EQ(renderer.layout().px_per_newton, 0.0);
  EXPECT_TRUE(ColorPixels(img, renderer.layout().ellipse_overlay, colors::kForceEllipse).empty());
  EXPECT_GT(RegionDiff(valid, img, renderer.layout().side_view), 0.0);
  // Negative semi-axes are invalid, not mirrored.
  bad = good;
  bad.state.traction.sagittal_semi_axes_n = {-100.0, 50.0};
  renderer.Render(bad);
  EXPECT_TRUE(Contains(renderer.no_data_fields(), "force_ellipse"));
}

TEST(NoData, SingleNanFieldsChangeOnlyTheirPanel) {
  History history;
  const DashboardInput good = testing::StepClimbInput(history);
  DashboardRenderer renderer;
  const cv::Mat valid = renderer.Render(good).clone();
  const Layout L = renderer.layout();

  DashboardInput bad = good;
  bad.state.wheel_rate_measured_radps[2] = kNoData;
  cv::Mat img = renderer.Render(bad).clone();
  EXPECT_EQ(renderer.no_data_fields(), std::vector<std::string>{"wheel_rate_measured[2]"});
  EXPECT_GT(RegionDiff(valid, img, L.wheel_panel), 0.0);
  EXPECT_EQ(RegionDiff(valid, img, L.twist_panel), 0.0);
  EXPECT_EQ(RegionDiff(valid, img, L.side_view), 0.0);

  bad = good;
  bad.state.sigma = std::nan("");
  bad.state.climb_margin = -std::numeric_limits<double>::infinity();
  img = renderer.Render(bad).clone();
  EXPECT_TRUE(Contains(renderer.no_data_fields(), "sigma"));
  EXPECT_TRUE(Contains(renderer.no_data_fields(), "climb_margin"));
  EXPECT_GT(RegionDiff(valid, img, L.sigma_panel), 0.0);
  EXPECT_EQ(RegionDiff(valid, img, L.wheel_panel), 0.0);

  bad = good;
  bad.state.front.alpha_rad = kNoData;
  bad.state.rear.beta_sigma_rad = kNoData;
  img = renderer.Render(bad).clone();
  EXPECT_TRUE(Contains(renderer.no_data_fields(), "front.alpha"));
  EXPECT_TRUE(Contains(renderer.no_data_fields(), "rear.beta_sigma"));
  EXPECT_GT(RegionDiff(valid, img, L.estimator_panel), 0.0);
  EXPECT_GT(RegionDiff(valid, img, L.side_view), 0.0);

  bad = good;
  bad.link.state_latency_s = kNoData;
  bad.diagnostics.has_diagnostics = false;
  img = renderer.Render(bad).clone();
  EXPECT_TRUE(Contains(renderer.no_data_fields(), "state_latency"));
  EXPECT_TRUE(Contains(renderer.no_data_fields(), "diagnostics"));
  EXPECT_GT(RegionDiff(valid, img, L.link_panel), 0.0);

  bad = good;
  bad.history = nullptr;
  img = renderer.Render(bad).clone();
  EXPECT_EQ(renderer.no_data_fields(), std::vector<std::string>{"history"});
  EXPECT_GT(RegionDiff(valid, img, L.sigma_panel), 0.0);
}

// Any mix of NaN, infinities, huge and negative values must render without a
// throw or crash (fixed seed; each trial corrupts a random subset of fields).
TEST(NoData, RandomGarbageNeverCrashes) {
  std::mt19937 rng(7);
  const double specials[] = {kNoData,
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(),
                             1e300,
                             -1e300,
                             0.0,
                             -1.0,
                             1e-300,
                             std::numeric_limits<double>::max()};
  auto pick = [&](double& v) {
    if (rng() % 3 == 0) v = specials[rng() % std::size(specials)];
  };
  DashboardRenderer renderer;
  for (int trial = 0; trial < 200; ++trial) {
    History history(8);
    DashboardInput in = testing::StepClimbInput(history);
    VehicleView& s = in.state;
    for (double* v : {&s.b_min_abs,
                      &s.d_condition,
                      &s.commanded[model::kVx],
                      &s.limited[model::kWz],
                      &s.measured[model::kVz],
                      &s.slip_residual_mps,
                      &s.saturation_scale,
                      &s.front.alpha_rad,
                      &s.front.beta_rad,
                      &s.front.gamma_rad,
                      &s.rear.alpha_rad,
                      &s.rear.gamma_rad,
                      &s.gamma0_rad,
                      &s.sigma,
                      &s.sigma_c,
                      &s.traction.sagittal_semi_axes_n[0],
                      &s.traction.sagittal_semi_axes_n[1],
                      &s.traction.sagittal_major_angle_rad,
                      &s.traction.moment_semi_axes_nm[0],
                      &s.traction.moment_axes_b[2],
                      &s.climb_margin,
                      &s.position_w_m.x,
                      &s.position_w_m.z,
                      &s.orientation_wb.w,
                      &s.orientation_wb.y,
                      &s.command_age_s,
                      &s.wheel_rate_command_radps[0],
                      &s.wheel_rate_measured_radps[5],
                      &in.description.wheel_radius_m,
                      &in.description.wheel_rate_limit_radps,
                      &in.description.max_linear_mps[0],
                      &in.description.front.axle_pod_m.x,
                      &in.description.cmd_timeout_s,
                      &in.description.terrain_x_m[1],
                      &in.description.terrain_z_m[2],
                      &in.link.state_rate_hz,
                      &in.link.state_age_s,
                      &in.diagnostics.loop_rate_hz}) {
      pick(*v);
    }
    if (rng() % 4 == 0) in.description.terrain_z_m.pop_back();  // mismatched lengths
    if (rng() % 4 == 0) s.mode = static_cast<Mode>(rng() % 7);
    if (rng() % 5 == 0) s.mode_detail = std::string(500, 'x');
    for (int i = 0; i < 12; ++i) {
      HistorySample h{100.0 + i * 0.02, 0.5, 0.5};
      pick(h.t_s);
      pick(h.sigma);
      pick(h.sigma_c);
      history.Push(h);
    }
    cv::Mat img;
    ASSERT_NO_THROW(img = renderer.Render(in)) << "trial " << trial;
    ASSERT_EQ(img.size(), cv::Size(1280, 720));
    // Garbage is rendered as no data, not caught as a render error.
    ASSERT_FALSE(Contains(renderer.no_data_fields(), "render_error")) << "trial " << trial;
  }
}

TEST(History, RingKeepsTheNewestInOrder) {
  History h(3);
  EXPECT_TRUE(h.empty());
  for (int i = 0; i < 5; ++i) h.Push({static_cast<double>(i), 0.0, 0.0});
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[0].t_s, 2.0);
  EXPECT_EQ(h[2].t_s, 4.0);
  EXPECT_EQ(h.back().t_s, 4.0);
  h.Clear();
  EXPECT_TRUE(h.empty());
  History zero(0);  // capacity is at least 1
  zero.Push({1.0, 0.0, 0.0});
  EXPECT_EQ(zero.size(), 1u);
}

TEST(Renderer, SameInputSamePixels) {
  History history;
  const DashboardInput in = testing::StepClimbInput(history);
  DashboardRenderer a;
  DashboardRenderer b;
  const cv::Mat first = a.Render(in).clone();
  a.Render(DashboardInput{});
  const cv::Mat again = a.Render(in).clone();
  EXPECT_EQ(cv::norm(first, again, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(first, b.Render(in), cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace rover::dashboard

namespace rover::dashboard {
namespace {

int CountNear(const cv::Mat& img, const cv::Rect& region, const cv::Scalar& color, double max_dist) {
  int n = 0;
  for (int y = region.y; y < region.y + region.height; ++y) {
    for (int x = region.x; x < region.x + region.width; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      const double d = std::sqrt(std::pow(p[0] - color[0], 2) + std::pow(p[1] - color[1], 2) +
                                 std::pow(p[2] - color[2], 2));
      if (d <= max_dist) ++n;
    }
  }
  return n;
}

// The estimate's confidence reaches the picture: the gamma 1-sigma band at
// each contact direction, the numbers in the estimator panel, and the badge.
TEST(EstimateConfidence, GammaBandWidthFollowsSigma) {
  History history;
  DashboardInput in = testing::StepClimbInput(history);
  DashboardRenderer renderer;
  in.state.confidence.gamma_sigma_rad = {2.0 * kDeg, 1.0 * kDeg, 1.0 * kDeg};
  const int narrow = CountNear(renderer.Render(in), renderer.layout().side_view, cv::Scalar(45, 95, 45), 6.0);
  EXPECT_NEAR(renderer.layout().gamma_band_half_angle_rad[0], 2.0 * kDeg, 1e-12);
  in.state.confidence.gamma_sigma_rad = {20.0 * kDeg, 1.0 * kDeg, 1.0 * kDeg};
  const int wide = CountNear(renderer.Render(in), renderer.layout().side_view, cv::Scalar(45, 95, 45), 6.0);
  EXPECT_NEAR(renderer.layout().gamma_band_half_angle_rad[0], 20.0 * kDeg, 1e-12);
  EXPECT_GT(wide, narrow + 200) << "a 10x wider band covers more of the side view";
  // Slipping turns the band orange; no sigma draws no band.
  in.state.confidence.pod_slipping = {true, false, false};
  const int orange =
      CountNear(renderer.Render(in), renderer.layout().side_view, cv::Scalar(20, 90, 170), 6.0);
  EXPECT_GT(orange, 200);
  in.state.confidence.gamma_sigma_rad = {kNoData, kNoData, kNoData};
  renderer.Render(in);
  EXPECT_EQ(renderer.layout().gamma_band_half_angle_rad[0], 0.0);
  EXPECT_TRUE(Contains(renderer.no_data_fields(), "front.gamma_sigma") == false)
      << "the end pod's own gamma variance is the fallback";
  EXPECT_TRUE(Contains(renderer.no_data_fields(), "central.gamma_sigma"));
}

TEST(EstimateConfidence, UncertainEstimateShowsTheDegradedBadge) {
  History history;
  DashboardInput in = testing::StepClimbInput(history);
  DashboardRenderer renderer;
  renderer.Render(in);
  EXPECT_TRUE(renderer.layout().uncertain_badge.empty());
  const int before =
      CountNear(renderer.Render(in), renderer.layout().estimator_panel, colors::kUncertainBadge, 10.0);
  EXPECT_EQ(before, 0);
  in.state.confidence.estimate_uncertain = true;
  const cv::Mat& img = renderer.Render(in);
  const cv::Rect badge = renderer.layout().uncertain_badge;
  ASSERT_FALSE(badge.empty());
  EXPECT_TRUE((badge & renderer.layout().estimator_panel) == badge);
  EXPECT_GT(CountNear(img, badge, colors::kUncertainBadge, 10.0), badge.area() / 2);
}

TEST(EstimateConfidence, SlipAndSigmaNumbersChangeTheTextPanel) {
  History history;
  DashboardInput in = testing::StepClimbInput(history);
  DashboardRenderer renderer;
  const cv::Mat first = renderer.Render(in).clone();
  const cv::Rect panel = renderer.layout().estimator_panel;
  in.state.confidence.pod_slip_mps[1] = 0.35;
  const cv::Mat slip = renderer.Render(in).clone();
  EXPECT_GT(cv::norm(first(panel), slip(panel), cv::NORM_L1), 0.0);
  EXPECT_EQ(cv::norm(first(renderer.layout().link_panel), slip(renderer.layout().link_panel), cv::NORM_L1),
            0.0);
  in.state.confidence.gamma_sigma_rad[2] = 7.0 * kDeg;
  const cv::Mat sigma = renderer.Render(in).clone();
  EXPECT_GT(cv::norm(slip(panel), sigma(panel), cv::NORM_L1), 0.0);
  in.state.confidence.pod_slip_mps = {kNoData, kNoData, kNoData};
  renderer.Render(in);
  EXPECT_TRUE(Contains(renderer.no_data_fields(), "front.slip"));
  EXPECT_TRUE(Contains(renderer.no_data_fields(), "central.slip"));
  EXPECT_TRUE(Contains(renderer.no_data_fields(), "rear.slip"));
}

// The bottom line of the estimator panel: however large cond(D) gets near a singular
// configuration, its value ends before the SINGULAR flag starts, and both stay inside
// the panel.
TEST(EstimatorPanel, LargeConditionNumberLeavesTheSingularFlagClear) {
  History history;
  DashboardInput in = testing::StepClimbInput(history);
  in.state.singular = true;
  in.state.confidence.pod_slipping = {true, true, true};
  DashboardRenderer renderer;
  for (const double condition : {4.2, 99999.9, 1.2e6, 3.4e17, 1e300}) {
    in.state.d_condition = condition;
    renderer.Render(in);
    const Layout& l = renderer.layout();
    ASSERT_FALSE(l.singular_label.empty()) << condition;
    EXPECT_TRUE((l.condition_value & l.singular_label).empty())
        << condition << ": value " << l.condition_value << ", flag " << l.singular_label;
    EXPECT_GE(l.singular_label.x - (l.condition_value.x + l.condition_value.width), 8) << condition;
    EXPECT_TRUE((l.condition_value & l.estimator_panel) == l.condition_value) << condition;
    EXPECT_TRUE((l.singular_label & l.estimator_panel) == l.singular_label) << condition;
  }
  in.state.singular = false;
  renderer.Render(in);
  EXPECT_TRUE(renderer.layout().singular_label.empty());
}

}  // namespace
}  // namespace rover::dashboard

namespace rover::dashboard {
namespace {

// Text comes from the glyph cache: every size the panels use is cached, in
// every configuration.
TEST(GlyphCache, EverySizeUsedIsCached) {
  History history;
  DashboardRenderer renderer;
  for (const auto& c : testing::AllConfigurations(history)) {
    renderer.Render(c.input);
    EXPECT_EQ(renderer.layout().uncached_text, 0) << c.name;
  }
}

// The cached glyphs reproduce OpenCV's Hershey text: the same width as
// cv::getTextSize, the same ink extent, and pixels within antialiasing of
// cv::putText's (pen positions are rounded to whole pixels).
TEST(GlyphCache, MatchesOpenCvText) {
  const char* samples[] = {"no vehicle state received",
                           "+0.300 +/- 1.10",
                           "sigma [1/m^2] (right)",
                           "DRIVING",
                           "x_K1 +62 deg",
                           "16:15:00.1 UTC",
                           "~!@#$%^&*()_{}|:\"<>?"};
  for (const auto& spec : render_detail::kFontSpecs) {
    for (const char* text : samples) {
      cv::Mat want(60, 760, CV_8UC3, cv::Scalar(20, 20, 20));
      cv::putText(want, text, {6, 40}, cv::FONT_HERSHEY_SIMPLEX, spec.scale, cv::Scalar(220, 200, 90),
                  spec.thickness, cv::LINE_AA);
      cv::Mat got(want.size(), CV_8UC3, cv::Scalar(20, 20, 20));
      render_detail::GlyphCache::Instance().Draw(got, text, {6, 40}, spec.scale, spec.thickness,
                                                 cv::Scalar(220, 200, 90));
      int base = 0;
      EXPECT_EQ(render_detail::GlyphCache::Instance().Width(text, spec.scale, spec.thickness),
                cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, spec.scale, spec.thickness, &base).width)
          << text << " at " << spec.scale;
      // Ink: clearly above the background (faint antialiasing fringes excluded).
      cv::Mat want_ink;
      cv::Mat got_ink;
      cv::cvtColor(want, want_ink, cv::COLOR_BGR2GRAY);
      cv::cvtColor(got, got_ink, cv::COLOR_BGR2GRAY);
      want_ink = want_ink > 45;
      got_ink = got_ink > 45;
      const cv::Rect a = cv::boundingRect(want_ink);
      const cv::Rect b = cv::boundingRect(got_ink);
      EXPECT_LE(std::abs(a.x - b.x) + std::abs(a.width - b.width), 1) << text << " at " << spec.scale;
      EXPECT_LE(std::abs(a.y - b.y) + std::abs(a.height - b.height), 1) << text << " at " << spec.scale;
      cv::Mat d;
      cv::absdiff(want(a), got(a), d);
      const cv::Scalar mean = cv::mean(d);
      EXPECT_LT((mean[0] + mean[1] + mean[2]) / 3.0, 12.0) << text << " at " << spec.scale;
    }
  }
}

TEST(HistoryDeathTest, IndexPastTheNewestSampleAborts) {
  History h(4);
  h.Push(HistorySample{});
  EXPECT_DEATH((void)h[1], "index past the newest sample");
}

}  // namespace
}  // namespace rover::dashboard

namespace rover::dashboard {
namespace {

int CountNearColor(const cv::Mat& img, const cv::Rect& region, const cv::Scalar& color, double max_dist) {
  int n = 0;
  for (int y = region.y; y < region.y + region.height; ++y) {
    for (int x = region.x; x < region.x + region.width; ++x) {
      const cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
      const double d = std::sqrt(std::pow(p[0] - color[0], 2) + std::pow(p[1] - color[1], 2) +
                                 std::pow(p[2] - color[2], 2));
      if (d <= max_dist) ++n;
    }
  }
  return n;
}

/// A prediction with nothing ahead: flat, every sample traced, no riser, no warning.
PredictionView FlatPrediction() {
  PredictionView p = testing::StepPrediction(false);
  for (std::size_t k = 0; k < p.n_samples; ++k) {
    p.samples[k].stability = 1.0;
    p.samples[k].known = {true, true, true};
  }
  p.min_stability = 1.0;
  p.n_risers = 0;
  p.warning.clear();
  p.warning_level = 0;
  p.known_ahead_m = 1.5;
  return p;
}

// The acceptance test of the strip: a riser the rear pod cannot climb and a stability
// falling below the critical threshold show as red curve, riser markers and the
// critical warning line; a flat prediction shows none of them.
TEST(PredictionStrip, RiserAndLowStabilityShowTheStripAndTheWarning) {
  History history;
  DashboardInput in = testing::StepClimbInput(history);
  in.prediction = testing::StepPrediction(true);
  DashboardRenderer renderer;
  const cv::Mat img = renderer.Render(in).clone();
  const Layout L = renderer.layout();
  EXPECT_TRUE(renderer.no_data_fields().empty())
      << "first: " << (renderer.no_data_fields().empty() ? "" : renderer.no_data_fields()[0]);
  EXPECT_TRUE(L.prediction_panel.contains(L.prediction_plot.tl()));
  EXPECT_FALSE(L.prediction_stale);
  // The warning line: a red box (white text on it) inside the strip.
  ASSERT_FALSE(L.prediction_warning.empty());
  EXPECT_EQ(L.prediction_warning & L.prediction_panel, L.prediction_warning);
  EXPECT_GT(CountNearColor(img, L.prediction_warning, colors::kPredictionCritical, 10.0),
            L.prediction_warning.area() / 2);
  EXPECT_EQ(L.prediction_riser_markers, 2);
  // Stability 0.18 at 1.0 m: the curve enters the critical band there.
  const int red = CountNearColor(img, L.prediction_plot, colors::kPredictionCritical, 10.0);
  EXPECT_GT(red, 30);

  in.prediction = FlatPrediction();
  const cv::Mat flat = renderer.Render(in).clone();
  EXPECT_TRUE(renderer.layout().prediction_warning.empty());
  EXPECT_EQ(renderer.layout().prediction_riser_markers, 0);
  EXPECT_EQ(CountNearColor(flat, L.prediction_plot, colors::kPredictionCritical, 10.0), 0);
  EXPECT_EQ(CountNearColor(flat, L.prediction_plot, colors::kPredictionWarn, 10.0), 0);
  EXPECT_GT(CountNearColor(flat, L.prediction_plot, colors::kPredictionOk, 10.0), 100);
  // Only the strip changed.
  EXPECT_GT(RegionDiff(img, flat, L.prediction_panel), 0.0);
  EXPECT_EQ(RegionDiff(img, flat, L.side_view), 0.0);
  EXPECT_EQ(RegionDiff(img, flat, L.sigma_panel), 0.0);
}

// A warn-level warning is an amber box with dark text; the curve stays out of red.
TEST(PredictionStrip, WarnLevelIsAmber) {
  History history;
  DashboardInput in = testing::StepClimbInput(history);  // its prediction warns of a riser
  DashboardRenderer renderer;
  const cv::Mat img = renderer.Render(in).clone();
  const Layout& L = renderer.layout();
  ASSERT_FALSE(L.prediction_warning.empty());
  EXPECT_GT(CountNearColor(img, L.prediction_warning, colors::kPredictionWarn, 10.0),
            L.prediction_warning.area() / 2);
  EXPECT_EQ(CountNearColor(img, L.prediction_plot, colors::kPredictionCritical, 10.0), 0);
}

// Ground nobody traced is greyed: the sample's prediction is traced 0.60 m ahead of
// the central axle, so the critical band's bottom row is grey at 1.3 m but not at
// 0.3 m; the curve keeps its band's colour there (no riser markers here: they are
// green or red wherever they stand).
TEST(PredictionStrip, UntracedGroundIsGreyed) {
  History history;
  DashboardInput in = testing::StepClimbInput(history);
  in.prediction.n_risers = 0;
  DashboardRenderer renderer;
  const cv::Mat img = renderer.Render(in).clone();
  const cv::Rect plot = renderer.layout().prediction_plot;
  auto px = [&](double d_m) { return plot.x + static_cast<int>(std::lround(d_m / 1.5 * (plot.width - 1))); };
  const cv::Vec3b& untraced = img.at<cv::Vec3b>(plot.y + plot.height - 4, px(1.3));
  const cv::Vec3b& traced = img.at<cv::Vec3b>(plot.y + plot.height - 4, px(0.3));
  EXPECT_EQ(untraced, cv::Vec3b(58, 58, 58));
  EXPECT_NE(traced, untraced);
  const cv::Rect right(px(0.7), plot.y, px(1.5) - px(0.7), plot.height);
  EXPECT_GT(CountNearColor(img, right, cv::Scalar(58, 58, 58), 1.0), right.area() / 2);
  EXPECT_GT(CountNearColor(img, right, colors::kPredictionOk, 10.0), 30);
}

// No prediction received, and one the vehicle could not make: the strip says so and
// the frame records "prediction" as missing; the reason is shown.
TEST(PredictionStrip, AbsentOrInvalidPredictionSaysSo) {
  History history;
  DashboardInput in = testing::StepClimbInput(history);
  DashboardRenderer renderer;
  const cv::Mat valid = renderer.Render(in).clone();
  const Layout L = renderer.layout();
  EXPECT_FALSE(Contains(renderer.no_data_fields(), "prediction"));

  in.prediction = PredictionView{};
  const cv::Mat absent = renderer.Render(in).clone();
  EXPECT_EQ(renderer.no_data_fields(), std::vector<std::string>{"prediction"});
  EXPECT_GT(CountNearColor(absent, L.prediction_panel, cv::Scalar(110, 110, 200), 10.0), 10);
  EXPECT_TRUE(renderer.layout().prediction_warning.empty());
  EXPECT_EQ(renderer.layout().prediction_riser_markers, 0);
  EXPECT_EQ(CountNearColor(absent, L.prediction_plot, colors::kPredictionOk, 10.0), 0);
  EXPECT_EQ(RegionDiff(valid, absent, L.side_view), 0.0);

  in.prediction.has_prediction = true;
  in.prediction.valid = false;
  in.prediction.reason = "no terrain memory yet";
  const cv::Mat invalid = renderer.Render(in).clone();
  EXPECT_EQ(renderer.no_data_fields(), std::vector<std::string>{"prediction"});
  EXPECT_GT(RegionDiff(absent, invalid, L.prediction_panel), 0.0);  // the reason, not "received"
  in.prediction.reason = "another reason";
  EXPECT_GT(RegionDiff(invalid, renderer.Render(in), L.prediction_panel), 0.0);
}

// A prediction older than kPredictionStaleS says so in a grey warning box.
TEST(PredictionStrip, StalePredictionIsMarked) {
  History history;
  DashboardInput in = testing::StepClimbInput(history);
  in.prediction.age_s = 0.9 * kPredictionStaleS;
  DashboardRenderer renderer;
  renderer.Render(in);
  EXPECT_FALSE(renderer.layout().prediction_stale);
  in.prediction.age_s = 3.4;
  const cv::Mat img = renderer.Render(in).clone();
  const Layout& L = renderer.layout();
  EXPECT_TRUE(L.prediction_stale);
  ASSERT_FALSE(L.prediction_warning.empty());
  EXPECT_GT(CountNearColor(img, L.prediction_warning, colors::kPredictionUnknown, 10.0),
            L.prediction_warning.area() / 2);
}

}  // namespace
}  // namespace rover::dashboard
