// rover-vehicle as a real process with a separate command publisher: when the
// publisher dies (SIGKILL) or freezes (SIGSTOP), the vehicle's published state
// shows zero wheel rates within cmd_timeout + 2 loop periods, and it moves again
// only on fresh enabled commands.
#include <signal.h>

#include <gtest/gtest.h>

#include "process.hpp"
#include "rover/common/clock.hpp"
#include "state_monitor.hpp"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;
constexpr double kCmdTimeoutS = 0.25;
constexpr double kPeriodS = 0.01;

class VehicleFailsafe : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = FreshDomainId();
    dds::ParticipantOptions options;
    options.domain_id = domain_;
    options.name = "vehicle_failsafe_test";
    std::string error;
    participant_ = dds::Participant::Create(options, &error);
    ASSERT_TRUE(participant_) << error;
    monitor_ = std::make_unique<StateMonitor>(*participant_, "rover1");
    ASSERT_TRUE(monitor_->ok());
    vehicle_ = Process::Start({ROVER_VEHICLE_BIN, "--domain", std::to_string(domain_),
                               "--vehicle-id", "rover1", "--course", "flat"});
    ASSERT_TRUE(vehicle_);
  }
  std::unique_ptr<Process> StartCommander() {
    return Process::Start({ROVER_TEST_COMMANDER_BIN, "--domain", std::to_string(domain_),
                           "--vehicle-id", "rover1", "--vx", "0.3"});
  }
  bool WaitDriving(std::chrono::milliseconds timeout) {
    return WaitUntil(
        [&] {
          msg::VehicleState s;
          return monitor_->HasLatest(&s) && s.mode() == msg::MODE_DRIVING &&
                 MaxAbsWheelCommand(s) > 1.0;
        },
        timeout);
  }
  // After a stop event at `event_index` in the state stream: the first state with zero
  // wheel commands, and its command age (time since the last accepted command).
  void ExpectStoppedInTime(std::size_t from_index, const std::string& what) {
    ASSERT_TRUE(WaitUntil(
        [&] {
          msg::VehicleState s;
          return monitor_->HasLatest(&s) && MaxAbsWheelCommand(s) == 0.0;
        },
        5s))
        << what << ": the vehicle never stopped\n"
        << vehicle_->LogTail();
    const auto states = monitor_->Snapshot();
    const msg::VehicleState* first_zero = nullptr;
    int64_t last_moving_stamp = 0;
    for (std::size_t i = from_index; i < states.size(); ++i) {
      if (MaxAbsWheelCommand(states[i]) > 0.0) {
        last_moving_stamp = states[i].stamp_ns();
      } else {
        first_zero = &states[i];
        break;
      }
    }
    ASSERT_NE(first_zero, nullptr);
    EXPECT_EQ(first_zero->mode(), msg::MODE_STOPPED_NO_COMMAND) << first_zero->mode_detail();
    // The vehicle's own account: time since the last accepted command when the
    // wheels reached zero.
    EXPECT_LE(first_zero->command_age_s(), kCmdTimeoutS + 2 * kPeriodS)
        << what << ": wheels reached zero " << first_zero->command_age_s()
        << " s after the last command";
    EXPECT_GT(first_zero->command_age_s(), kCmdTimeoutS - 0.03) << "stopped before the timeout?";
    // And from the state stamps: the last moving state is within the timeout window.
    EXPECT_LE(NsToS(first_zero->stamp_ns() - last_moving_stamp), kCmdTimeoutS + 2 * kPeriodS);
  }

  int domain_ = 0;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<StateMonitor> monitor_;
  std::unique_ptr<Process> vehicle_;
};

TEST_F(VehicleFailsafe, CommanderKilledStopsWithinTimeoutAndOnlyFreshCommandsRestart) {
  auto commander = StartCommander();
  ASSERT_TRUE(commander);
  ASSERT_TRUE(WaitDriving(20s)) << vehicle_->LogTail() << commander->LogTail();
  const std::size_t before = monitor_->Count();
  commander->Signal(SIGKILL);
  ExpectStoppedInTime(before, "SIGKILL");
  // Stays stopped with nobody commanding.
  std::this_thread::sleep_for(500ms);
  msg::VehicleState s;
  ASSERT_TRUE(monitor_->HasLatest(&s));
  EXPECT_EQ(MaxAbsWheelCommand(s), 0.0);
  // A restarted commander (fresh, enabled commands) drives it again.
  auto again = StartCommander();
  EXPECT_TRUE(WaitDriving(20s)) << vehicle_->LogTail();
}

TEST_F(VehicleFailsafe, CommanderStoppedStopsAndResumesOnFreshCommands) {
  auto commander = StartCommander();
  ASSERT_TRUE(commander);
  ASSERT_TRUE(WaitDriving(20s)) << vehicle_->LogTail() << commander->LogTail();
  const std::size_t before = monitor_->Count();
  commander->Signal(SIGSTOP);
  ExpectStoppedInTime(before, "SIGSTOP");
  commander->Signal(SIGCONT);
  // Its next commands are stamped after the stop: they re-arm the vehicle.
  EXPECT_TRUE(WaitDriving(10s)) << vehicle_->LogTail();
}

TEST_F(VehicleFailsafe, SigtermZeroesTheWheelsAndExitsCleanly) {
  auto commander = StartCommander();
  ASSERT_TRUE(WaitDriving(20s)) << vehicle_->LogTail();
  vehicle_->Signal(SIGTERM);
  const auto code = vehicle_->Wait(10s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << vehicle_->LogTail();
  ASSERT_TRUE(WaitUntil([&] {
    msg::VehicleState s;
    return monitor_->HasLatest(&s) && s.mode_detail() == "vehicle shutting down";
  }, 2s));
  msg::VehicleState last;
  monitor_->HasLatest(&last);
  EXPECT_EQ(MaxAbsWheelCommand(last), 0.0);
}

}  // namespace
}  // namespace rover::testing
