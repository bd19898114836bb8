#include "rover/operator/vehicle_directory.hpp"

#include <gtest/gtest.h>

namespace rover::op {
namespace {

constexpr int64_t kNsPerMs = 1'000'000;

TEST(VehicleDirectory, OneRowPerVehicleWithModeAgeRateAndDescription) {
  VehicleDirectory d;
  for (int i = 0; i <= 50; ++i) d.OnState("rover2", "DRIVING", "", i * 20 * kNsPerMs);  // 50 Hz for 1 s
  d.OnState("rover1", "STOPPED", "waiting for a fresh enable", 500 * kNsPerMs);
  d.OnDescription("rover2", "dds", "step");
  d.OnDescription("rover3", "sim", "flat");  // described (transient local) but silent
  const auto rows = d.Rows(1500 * kNsPerMs);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].vehicle_id, "rover1");
  EXPECT_EQ(rows[0].mode, "STOPPED");
  EXPECT_NEAR(rows[0].link_age_s, 1.0, 1e-12);
  EXPECT_EQ(rows[1].vehicle_id, "rover2");
  EXPECT_NEAR(rows[1].state_rate_hz, 50.0, 1e-9);
  EXPECT_NEAR(rows[1].link_age_s, 0.5, 1e-12);
  EXPECT_EQ(rows[1].plant, "dds");
  EXPECT_EQ(rows[1].terrain, "step");
  EXPECT_EQ(rows[2].states, 0u);
  EXPECT_EQ(rows[2].link_age_s, -1.0);

  const std::string table = FormatVehicleTable(rows);
  EXPECT_EQ(table.substr(0, table.find('\n')), "ID      MODE     LINK AGE  RATE     PLANT  COURSE  DETAIL");
  EXPECT_NE(table.find("rover2  DRIVING  0.50 s    50.0 Hz  dds    step"), std::string::npos) << table;
  EXPECT_NE(table.find("rover3  -        never     -        sim    flat"), std::string::npos) << table;
  EXPECT_NE(table.find("waiting for a fresh enable"), std::string::npos);
}

}  // namespace
}  // namespace rover::op
