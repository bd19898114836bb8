// Another vendor's DDS drives roverlink: a Cyclone DDS process publishes
// geometry_msgs Twist on rt/cmd_vel and reads rover::msg::VehicleState from
// rt/rover/state; the Fast DDS vehicle must follow it.
#include <gtest/gtest.h>

#include <regex>

#include "process.hpp"
#include "vehicle_args.hpp"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;

TEST(CycloneInterop, CycloneDdsPeerDrivesTheVehicleOverCmdVelAndReadsItsState) {
  const int domain = FreshDomainId();
  auto vehicle =
      Process::Start(VehicleArgv(ROVER_VEHICLE_BIN, domain, {"--vehicle-id", "rover1", "--course", "flat"}));
  ASSERT_TRUE(vehicle);
  auto peer =
      Process::Start({ROVER_CYCLONE_PEER_BIN, std::to_string(domain), "rover1", "0.3", "6"},
                     ProcessOptions{"", {std::string("CYCLONEDDS_URI=file://") + ROVER_CYCLONE_CONFIG}, {}});
  ASSERT_TRUE(peer);
  const auto code = peer->Wait(30s);
  ASSERT_TRUE(code.has_value()) << peer->LogTail();
  const std::string log = ReadFile(peer->log_path());
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(log, m, std::regex(R"(summary states=(\d+) moved_m=([-0-9.]+) driving=(\d))")))
      << peer->LogTail() << vehicle->LogTail();
  const int states = std::stoi(m[1]);
  const double moved = std::stod(m[2]);
  // ~6 s of state at 50 Hz read by Cyclone; driven at 0.3 m/s for most of it.
  EXPECT_GT(states, 100) << peer->LogTail();
  EXPECT_EQ(m[3], "1");
  EXPECT_GT(moved, 0.8) << peer->LogTail();
  EXPECT_LT(moved, 0.3 * 6.0 + 0.05);
  EXPECT_NE(log.find("source=cmd_vel"), std::string::npos)
      << "the vehicle did not report cmd_vel as its source";
  EXPECT_EQ(*code, 0) << peer->LogTail();
}

}  // namespace
}  // namespace rover::testing
