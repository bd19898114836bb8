#include "rover/operator/convert.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "rover/dashboard/renderer.hpp"

namespace rover::op {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool Has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

msg::VehicleState PlausibleState() {
  msg::VehicleState s;
  s.vehicle_id("rover1");
  s.stamp_ns(1'765'000'000'000'000'000);
  s.seq(42);
  s.mode(msg::MODE_DRIVING);
  s.mode_detail("following rover/cmd");
  s.sigma(310.0);
  s.sigma_c(1.1);
  s.front().alpha_rad(0.2);
  std::array<double, 16> cov{};
  cov[0] = 0.0004;  // alpha sigma 0.02 rad
  cov[5] = 0.0009;  // beta sigma 0.03 rad
  s.front().covariance(cov);
  s.front().gamma_variance_rad2(0.01);
  s.front().in_contact(true);
  s.traction().sagittal_semi_axes_n({400.0, 150.0});
  s.traction().sagittal_major_angle_rad(0.1);
  s.position_w_m().x(2.5);
  s.orientation_wb().w(1.0);
  s.command_age_s(0.012);
  s.limited_twist().linear_mps().x(0.3);
  s.wheel_rate_command_radps({1.25, 1.25, 1.25, 1.25, 1.25, 1.25});
  return s;
}

TEST(FromIdlState, CopiesFieldsAndTakesSquareRootsOfVariances) {
  const auto v = FromIdl(PlausibleState());
  EXPECT_TRUE(v.has_state);
  EXPECT_EQ(v.vehicle_id, "rover1");
  EXPECT_EQ(v.seq, 42u);
  EXPECT_EQ(v.mode, dashboard::Mode::kDriving);
  EXPECT_EQ(v.mode_detail, "following rover/cmd");
  EXPECT_DOUBLE_EQ(v.sigma, 310.0);
  EXPECT_DOUBLE_EQ(v.front.alpha_rad, 0.2);
  EXPECT_NEAR(v.front.alpha_sigma_rad, 0.02, 1e-15);
  EXPECT_NEAR(v.front.beta_sigma_rad, 0.03, 1e-15);
  EXPECT_NEAR(v.front.gamma_sigma_rad, 0.1, 1e-15);
  EXPECT_TRUE(v.front.has_contact);
  EXPECT_TRUE(v.front.in_contact);
  EXPECT_DOUBLE_EQ(v.traction.sagittal_semi_axes_n[0], 400.0);
  EXPECT_DOUBLE_EQ(v.traction.sagittal_semi_axes_n[1], 150.0);
  EXPECT_DOUBLE_EQ(v.position_w_m.x, 2.5);
  EXPECT_DOUBLE_EQ(v.orientation_wb.w, 1.0);
  EXPECT_DOUBLE_EQ(v.limited[model::kVx], 0.3);
  EXPECT_DOUBLE_EQ(v.wheel_rate_command_radps[5], 1.25);
  EXPECT_DOUBLE_EQ(v.command_age_s, 0.012);
}

TEST(FromIdlState, CopiesTheEstimateConfidenceInWheelOrder) {
  auto s = PlausibleState();
  s.pod_slip_mps({0.05, -0.01, 0.2});
  s.pod_slipping({false, false, true});
  s.gamma_sigma_rad({0.02, 0.01, 0.3});
  s.estimate_uncertain(true);
  const auto v = FromIdl(s);
  EXPECT_DOUBLE_EQ(v.confidence.pod_slip_mps[0], 0.05);
  EXPECT_DOUBLE_EQ(v.confidence.pod_slip_mps[1], -0.01);
  EXPECT_DOUBLE_EQ(v.confidence.pod_slip_mps[2], 0.2);
  EXPECT_FALSE(v.confidence.pod_slipping[0]);
  EXPECT_TRUE(v.confidence.pod_slipping[2]);
  EXPECT_DOUBLE_EQ(v.confidence.gamma_sigma_rad[2], 0.3);
  EXPECT_TRUE(v.confidence.estimate_uncertain);
}

TEST(FromIdlState, NegativeOrNonFiniteVarianceIsNoDataNotAnError) {
  auto s = PlausibleState();
  std::array<double, 16> cov{};
  cov[0] = -1e-6;  // a broken filter
  cov[5] = kNaN;
  s.rear().covariance(cov);
  s.rear().gamma_variance_rad2(std::numeric_limits<double>::infinity());
  const auto v = FromIdl(s);
  EXPECT_TRUE(std::isnan(v.rear.alpha_sigma_rad));
  EXPECT_TRUE(std::isnan(v.rear.beta_sigma_rad));
  EXPECT_TRUE(std::isnan(v.rear.gamma_sigma_rad));
}

TEST(FromIdlState, ModeOutsideTheEnumIsNoState) {
  EXPECT_EQ(FromIdl(static_cast<msg::VehicleMode>(17)), dashboard::Mode::kNoState);
  EXPECT_EQ(ModeText(static_cast<msg::VehicleMode>(17)), "UNKNOWN(17)");
  EXPECT_EQ(FromIdl(msg::MODE_ESTOP), dashboard::Mode::kEstop);
  EXPECT_EQ(FromIdl(msg::MODE_STOPPED_NO_COMMAND), dashboard::Mode::kStoppedNoCommand);
  EXPECT_EQ(ModeText(msg::MODE_STOPPED_NO_COMMAND), "STOPPED_NO_COMMAND");
}

TEST(FromIdlState, NaNFieldsRenderAsNoDataWithoutCrashing) {
  auto s = PlausibleState();
  s.sigma(kNaN);
  s.climb_margin(kNaN);
  s.command_age_s(kNaN);
  s.traction().sagittal_semi_axes_n({kNaN, kNaN});
  s.front().alpha_rad(kNaN);
  s.orientation_wb().w(kNaN);
  dashboard::DashboardInput in;
  in.state = FromIdl(s);
  dashboard::DashboardRenderer renderer;
  const cv::Mat& image = renderer.Render(in);
  EXPECT_EQ(image.cols, 1280);
  EXPECT_EQ(image.rows, 720);
  const auto& missing = renderer.no_data_fields();
  EXPECT_TRUE(Has(missing, "sigma"));
  EXPECT_TRUE(Has(missing, "force_ellipse"));
  EXPECT_TRUE(Has(missing, "front.alpha"));
  EXPECT_TRUE(Has(missing, "climb_margin"));
  EXPECT_TRUE(Has(missing, "description")) << "no description received";
  EXPECT_TRUE(Has(missing, "diagnostics"));
}

TEST(FromIdlDescription, UnequalTerrainProfilesAreCutToTheShorter) {
  msg::VehicleDescription d;
  d.vehicle_id("rover1");
  d.model_name("roburoc6");
  d.wheel_radius_m(0.24);
  d.terrain_x_m({0.0, 1.0, 2.0});
  d.terrain_z_m({0.0, 0.4});
  const auto v = FromIdl(d);
  EXPECT_TRUE(v.has_description);
  EXPECT_EQ(v.model_name, "roburoc6");
  EXPECT_DOUBLE_EQ(v.wheel_radius_m, 0.24);
  ASSERT_EQ(v.terrain_x_m.size(), 2u);
  ASSERT_EQ(v.terrain_z_m.size(), 2u);
  EXPECT_DOUBLE_EQ(v.terrain_z_m[1], 0.4);
}

TEST(FromIdlDiagnostics, RejectedTotalSumsTheThreeRejectCounters) {
  msg::Diagnostics d;
  d.rejected_nonfinite(1);
  d.rejected_stale(2);
  d.rejected_old_seq(4);
  d.clamped_out_of_range(100);  // clamped commands are not rejected
  d.watchdog_trips(3);
  const auto v = FromIdl(d);
  EXPECT_TRUE(v.has_diagnostics);
  EXPECT_EQ(v.rejected_total, 7u);
  EXPECT_EQ(v.watchdog_trips, 3u);
}

msg::Prediction PredictionWithARiser() {
  msg::Prediction p;
  p.vehicle_id("rover1");
  p.seq(9);
  p.valid(true);
  p.known_ahead_m(0.6);
  p.min_stability(0.2);
  p.min_stability_distance_m(1.05);
  p.stability_warn(0.45);
  p.stability_critical(0.2);
  for (int k = 0; k <= 30; ++k) {
    msg::PredictedConfiguration c;
    c.distance_m(0.05 * k);
    c.placed(k != 7);
    c.known({false, k <= 12, true});
    c.stability(1.0 - 0.02 * k);
    c.sigma_c(1.1);
    c.saturates(k == 21);
    p.samples().push_back(c);
  }
  msg::RiserAhead r;
  r.pod(2);
  r.height_m(-0.2);
  r.complete(false);
  r.distance_m(1.1);
  r.time_s(-1.0);
  r.climb_margin(0.7);
  r.climbable(false);
  p.risers().push_back(r);
  p.warning("rear pod meets a 0.20 m drop: climb margin 0.70");
  p.warning_level(2);
  return p;
}

TEST(FromIdlPrediction, CopiesSamplesRisersAndTheWarning) {
  const auto v = FromIdl(PredictionWithARiser());
  EXPECT_TRUE(v.has_prediction);
  EXPECT_TRUE(v.valid);
  EXPECT_EQ(v.seq, 9u);
  EXPECT_TRUE(std::isnan(v.age_s)) << "the receiver fills the age";
  EXPECT_DOUBLE_EQ(v.known_ahead_m, 0.6);
  EXPECT_DOUBLE_EQ(v.min_stability, 0.2);
  EXPECT_DOUBLE_EQ(v.min_stability_distance_m, 1.05);
  EXPECT_DOUBLE_EQ(v.stability_warn, 0.45);
  EXPECT_DOUBLE_EQ(v.stability_critical, 0.2);
  ASSERT_EQ(v.n_samples, 31u);
  EXPECT_DOUBLE_EQ(v.samples[20].distance_m, 1.0);
  EXPECT_DOUBLE_EQ(v.samples[20].stability, 0.6);
  EXPECT_FALSE(v.samples[7].placed);
  EXPECT_TRUE(v.samples[12].known[1]);
  EXPECT_FALSE(v.samples[13].known[1]);
  EXPECT_FALSE(v.samples[0].known[0]);
  EXPECT_TRUE(v.samples[0].known[2]);
  EXPECT_TRUE(v.samples[21].saturates);
  ASSERT_EQ(v.n_risers, 1u);
  EXPECT_EQ(v.risers[0].pod, 2);
  EXPECT_DOUBLE_EQ(v.risers[0].height_m, -0.2);
  EXPECT_FALSE(v.risers[0].complete);
  EXPECT_DOUBLE_EQ(v.risers[0].time_s, -1.0);
  EXPECT_DOUBLE_EQ(v.risers[0].climb_margin, 0.7);
  EXPECT_FALSE(v.risers[0].climbable);
  EXPECT_EQ(v.warning, "rear pod meets a 0.20 m drop: climb margin 0.70");
  EXPECT_EQ(v.warning_level, 2);
}

TEST(FromIdlPrediction, InvalidKeepsTheReasonAndDropsTheNumbers) {
  auto p = PredictionWithARiser();
  p.valid(false);
  p.reason("no terrain memory yet");
  const auto v = FromIdl(p);
  EXPECT_TRUE(v.has_prediction);
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.reason, "no terrain memory yet");
  EXPECT_EQ(v.n_samples, 0u);
  EXPECT_EQ(v.n_risers, 0u);
}

TEST(FromIdlPrediction, OversizedSequencesAndLevelsAreCut) {
  auto p = PredictionWithARiser();
  for (int k = 0; k < 10; ++k) p.samples().push_back(p.samples().back());
  for (int k = 0; k < 10; ++k) p.risers().push_back(p.risers().back());
  p.warning_level(7);
  const auto v = FromIdl(p);
  EXPECT_EQ(v.n_samples, dashboard::kMaxPredictedSamples);
  EXPECT_EQ(v.n_risers, dashboard::kMaxRisersAhead);
  EXPECT_EQ(v.warning_level, 2);
}

TEST(ToLinkHealth, BeforeAnyStateTheLinkValuesAreNoData) {
  LinkSnapshot never;
  const auto h = ToLinkHealth(never, 50.0, 10, "mission", "waiting for the vehicle");
  EXPECT_TRUE(std::isnan(h.state_rate_hz));
  EXPECT_TRUE(std::isnan(h.state_latency_s));
  EXPECT_TRUE(std::isnan(h.state_age_s));
  EXPECT_DOUBLE_EQ(h.command_rate_hz, 50.0);
  EXPECT_EQ(h.commands_sent, 10u);
  EXPECT_EQ(h.input_source, "mission");
}

TEST(ToLinkHealth, LinkLostIsShownInTheDetail) {
  LinkSnapshot s;
  s.ever_received = true;
  s.lost = true;
  s.state_age_s = 1.5;
  const auto h = ToLinkHealth(s, 50.0, 10, "keyboard", "speed 0.50 m/s");
  EXPECT_DOUBLE_EQ(h.state_age_s, 1.5);
  EXPECT_EQ(h.input_detail, "LINK LOST  speed 0.50 m/s");
}

TEST(ToIdl, CommandAndEstopCarrySeqStampAndIds) {
  OutgoingCommand c;
  c.seq = 7;
  c.stamp_ns = 123;
  c.enable = true;
  c.twist[model::kVx] = 0.3;
  c.twist[model::kWz] = -0.1;
  msg::BodyTwistCommand m;
  ToIdl(c, "rover1", "op", &m);
  EXPECT_EQ(m.vehicle_id(), "rover1");
  EXPECT_EQ(m.operator_id(), "op");
  EXPECT_EQ(m.seq(), 7u);
  EXPECT_EQ(m.stamp_ns(), 123);
  EXPECT_TRUE(m.enable());
  EXPECT_FALSE(m.assist_override());
  EXPECT_DOUBLE_EQ(m.twist().linear_mps().x(), 0.3);
  EXPECT_DOUBLE_EQ(m.twist().angular_radps().z(), -0.1);

  OutgoingEstop e{9, 456, true, "why"};
  msg::EmergencyStop em;
  ToIdl(e, "rover1", "op", &em);
  EXPECT_EQ(em.seq(), 9u);
  EXPECT_EQ(em.stamp_ns(), 456);
  EXPECT_TRUE(em.engaged());
  EXPECT_EQ(em.reason(), "why");
}

TEST(ToIdl, CompressedImageSplitsTheStampIntoSecondsAndNanoseconds) {
  foxglove::CompressedImage img;
  ToIdl({0xFF, 0xD8, 0xFF}, "jpeg", 1'765'000'000'250'000'000, "dashboard/rover1", &img);
  EXPECT_EQ(img.timestamp().sec(), 1'765'000'000u);
  EXPECT_EQ(img.timestamp().nsec(), 250'000'000u);
  EXPECT_EQ(img.format(), "jpeg");
  EXPECT_EQ(img.frame_id(), "dashboard/rover1");
  EXPECT_EQ(img.data().size(), 3u);
}

}  // namespace
}  // namespace rover::op
