#include "rover/operator/estop_output.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace rover::op {
namespace {

using input::EstopAction;

constexpr int64_t kEstopStartWallNs = 1'765'000'000'000'000'000;
constexpr double kHeartbeatPeriodS = 0.5;

// Records what reached the "wire"; `accept` says whether DDS takes the next sample.
struct FakeWire {
  bool accept = true;
  std::vector<msg::EmergencyStop> taken;
  EstopOutput::WriteFn Fn() {
    return [this](const msg::EmergencyStop& m) {
      if (accept) taken.push_back(m);
      return accept;
    };
  }
};

TEST(EstopOutput, EngageGoesOutWithIdsAndReason) {
  FakeWire wire;
  EstopOutput out("rover1", "op1", kEstopStartWallNs, kHeartbeatPeriodS, wire.Fn());
  const Status sent = out.Send(EstopAction::kEngage, "keyboard", kEstopStartWallNs + 1, 0);
  ASSERT_TRUE(sent.ok()) << sent.message();
  ASSERT_EQ(wire.taken.size(), 1u);
  EXPECT_TRUE(wire.taken[0].engaged());
  EXPECT_EQ(wire.taken[0].vehicle_id(), "rover1");
  EXPECT_EQ(wire.taken[0].operator_id(), "op1");
  EXPECT_EQ(wire.taken[0].reason(), "keyboard");
  EXPECT_EQ(out.failed_writes(), 0u);
}

TEST(EstopOutput, NoActionWritesNothing) {
  FakeWire wire;
  EstopOutput out("rover1", "op1", kEstopStartWallNs, kHeartbeatPeriodS, wire.Fn());
  EXPECT_TRUE(out.Send(EstopAction::kNone, "keyboard", kEstopStartWallNs + 1, 0).ok());
  EXPECT_TRUE(wire.taken.empty());
}

TEST(EstopOutput, AWriteDdsRefusesIsAnErrorNamingTheActionAndVehicle) {
  FakeWire wire;
  wire.accept = false;
  EstopOutput out("rover1", "op1", kEstopStartWallNs, kHeartbeatPeriodS, wire.Fn());
  const Status sent = out.Send(EstopAction::kEngage, "mission segment", kEstopStartWallNs + 1, 0);
  EXPECT_EQ(sent.code(), StatusCode::kUnavailable);
  EXPECT_NE(sent.message().find("e-stop ENGAGE to 'rover1'"), std::string::npos) << sent.message();
  EXPECT_NE(sent.message().find("NOT sent"), std::string::npos) << sent.message();
  EXPECT_EQ(out.failed_writes(), 1u);

  // The retry is a new sample (new seq) and goes out once DDS takes it.
  wire.accept = true;
  ASSERT_TRUE(out.Send(EstopAction::kEngage, "mission segment", kEstopStartWallNs + 2, 1).ok());
  ASSERT_EQ(wire.taken.size(), 1u);
  EXPECT_TRUE(wire.taken[0].engaged());
}

TEST(EstopOutput, AFailedHeartbeatIsReturnedAndTheNextOneRetries) {
  FakeWire wire;
  EstopOutput out("rover1", "op1", kEstopStartWallNs, kHeartbeatPeriodS, wire.Fn());
  ASSERT_TRUE(out.Send(EstopAction::kEngage, "keyboard", kEstopStartWallNs + 1, 0).ok());
  const int64_t period_ns = 500'000'000;
  EXPECT_TRUE(out.Heartbeat(period_ns / 2).ok());  // not due: nothing written
  EXPECT_EQ(wire.taken.size(), 1u);

  wire.accept = false;
  const Status hb = out.Heartbeat(period_ns);
  EXPECT_EQ(hb.code(), StatusCode::kUnavailable);
  EXPECT_NE(hb.message().find("heartbeat"), std::string::npos) << hb.message();
  EXPECT_NE(hb.message().find("engaged"), std::string::npos) << hb.message();

  wire.accept = true;
  EXPECT_TRUE(out.Heartbeat(2 * period_ns).ok());
  ASSERT_EQ(wire.taken.size(), 2u);
  EXPECT_EQ(wire.taken[1].seq(), wire.taken[0].seq());  // the same sample again
  EXPECT_TRUE(wire.taken[1].engaged());
}

}  // namespace
}  // namespace rover::op
