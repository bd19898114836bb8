// --log-level reaches the debug and trace calls (every level is compiled in, the level
// is a runtime choice): rover-vehicle run briefly at debug prints debug lines, among
// them the endpoint matches a field engineer looks for; at info it prints none.
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "process.hpp"
#include "state_monitor.hpp"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// Runs the vehicle for a short while with a state reader on its domain, so that its
// state writer matches; returns the vehicle's log.
std::string RunVehicle(const std::string& level) {
  const int domain = FreshDomainId();
  dds::ParticipantOptions options;
  options.domain_id = domain;
  options.name = "log_level_test";
  auto created = dds::Participant::Create(options);
  EXPECT_TRUE(created.ok()) << created.status().message();
  if (!created.ok()) return {};
  const auto participant = std::move(created).value();
  StateMonitor monitor(*participant, "rover1");
  EXPECT_TRUE(monitor.ok());
  auto vehicle = Process::Start({ROVER_VEHICLE_BIN, "--domain", std::to_string(domain), "--vehicle-id",
                                 "rover1", "--course", "flat", "--duration", "3", "--log-level", level});
  EXPECT_TRUE(vehicle);
  if (!vehicle) return {};
  // The vehicle publishes state once its writer matched our reader.
  EXPECT_TRUE(WaitUntil([&] { return monitor.Count() > 0; }, 20s)) << vehicle->LogTail();
  const std::optional<int> code = vehicle->Wait(30s);
  EXPECT_EQ(code, std::optional<int>(0)) << vehicle->LogTail();
  return ReadFile(vehicle->log_path());
}

TEST(LogLevel, DebugPrintsDebugLines) {
  const std::string log = RunVehicle("debug");
  EXPECT_NE(log.find("] debug "), std::string::npos) << log;
  EXPECT_NE(log.find("matched a reader"), std::string::npos) << log;
  EXPECT_NE(log.find("] info "), std::string::npos) << log;
}

TEST(LogLevel, InfoPrintsNoDebugLines) {
  const std::string log = RunVehicle("info");
  EXPECT_NE(log.find("] info "), std::string::npos) << log;
  EXPECT_EQ(log.find("] debug "), std::string::npos) << log;
  EXPECT_EQ(log.find("] trace "), std::string::npos) << log;
}

}  // namespace
}  // namespace rover::testing
