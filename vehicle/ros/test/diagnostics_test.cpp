#include "rover/ros/diagnostics.hpp"

#include <gtest/gtest.h>

namespace rover::ros {
namespace {

DiagnosticsInput Nominal() {
  DiagnosticsInput in;
  in.hardware_id = "rover1";
  in.loop_rate_hz = 100.0;
  in.period_p50_s = in.period_p99_s = in.period_max_s = 0.01;
  in.compute_p99_s = 50e-6;
  in.cycles = 1000;
  in.mode = "DRIVING";
  in.source = "rover/cmd";
  in.ever_commanded = true;
  in.estimate_valid = true;
  in.plant_kind = "sim";
  return in;
}

TEST(Diagnostics, NominalIsAllOkWithFiveStatuses) {
  const auto s = BuildDiagnostics(Nominal(), {}, "rover-vehicle: ");
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(s[0].name, "rover-vehicle: control loop");
  for (const auto& st : s) EXPECT_EQ(st.level, Level::kOk) << st.name << ": " << st.message;
  for (const auto& st : s) EXPECT_EQ(st.hardware_id, "rover1");
}

TEST(Diagnostics, ThresholdsGiveWarnAndError) {
  const DiagnosticThresholds th;
  auto in = Nominal();
  in.period_p99_s = 0.0125;  // 1.25 x nominal
  EXPECT_EQ(BuildDiagnostics(in, th, "")[0].level, Level::kWarn);
  in.period_p99_s = 0.025;
  EXPECT_EQ(BuildDiagnostics(in, th, "")[0].level, Level::kError);
  in = Nominal();
  in.missed_deadlines = 1;
  EXPECT_EQ(BuildDiagnostics(in, th, "")[0].level, Level::kWarn);
  in = Nominal();
  in.watchdog_stopped = true;
  EXPECT_EQ(BuildDiagnostics(in, th, "")[1].level, Level::kWarn);
  in.estop_latched = true;
  EXPECT_EQ(BuildDiagnostics(in, th, "")[1].level, Level::kError);
  in = Nominal();
  in.rejected = 3;
  EXPECT_EQ(BuildDiagnostics(in, th, "")[2].level, Level::kWarn);
  in = Nominal();
  in.alpha_sigma_max_rad = 0.1;
  EXPECT_EQ(BuildDiagnostics(in, th, "")[3].level, Level::kWarn);
  in.estimate_valid = false;
  EXPECT_EQ(BuildDiagnostics(in, th, "")[3].level, Level::kError);
  in = Nominal();
  in.plant_healthy = false;
  in.plant_detail = "plant: sensor frames stale";
  const auto s = BuildDiagnostics(in, th, "");
  EXPECT_EQ(s[4].level, Level::kError);
  EXPECT_EQ(s[4].message, "plant: sensor frames stale");
}

}  // namespace
}  // namespace rover::ros
