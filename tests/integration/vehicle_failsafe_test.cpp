// rover-vehicle as a real process with a separate command publisher: when the
// publisher dies (SIGKILL) or freezes (SIGSTOP), the vehicle's published state
// shows zero wheel rates within cmd_timeout + 2 loop periods, and it moves again
// only on fresh enabled commands.
#include <sched.h>
#include <signal.h>
#include <sys/types.h>

#include <dirent.h>

#include <fstream>
#include <sstream>
#include <string>
#include <thread>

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

// With --rt-priority only the loop thread runs at SCHED_FIFO: the DDS threads and the
// state thread (DDS writes, monitoring) keep normal scheduling. Threads inherit the
// policy of their creator; the state thread once did not keep normal scheduling.
TEST(VehicleRealtime, OnlyTheLoopThreadIsRealtime) {
  const int domain = FreshDomainId();
  auto vehicle = Process::Start({ROVER_VEHICLE_BIN, "--domain", std::to_string(domain),
                                 "--vehicle-id", "rover-rt", "--course", "flat",
                                 "--rt-priority", "5", "--duration", "20"});
  ASSERT_TRUE(vehicle);
  auto log = [&] {
    std::ifstream in(vehicle->log_path());
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  ASSERT_TRUE(WaitUntil(
      [&] {
        const std::string text = log();
        return text.find("loop thread: SCHED_FIFO") != std::string::npos ||
               text.find("cannot use SCHED_FIFO") != std::string::npos;
      },
      20s))
      << vehicle->LogTail();
  if (log().find("cannot use SCHED_FIFO") != std::string::npos) {
    GTEST_SKIP() << "no permission for SCHED_FIFO here (needs root or CAP_SYS_NICE)";
  }
  std::this_thread::sleep_for(200ms);  // the loop runs; every thread exists
  const std::string task_dir = "/proc/" + std::to_string(vehicle->pid()) + "/task";
  DIR* dir = opendir(task_dir.c_str());
  ASSERT_NE(dir, nullptr);
  int fifo = 0;
  int normal = 0;
  while (const dirent* e = readdir(dir)) {
    if (e->d_name[0] == '.') continue;
    const int policy = sched_getscheduler(static_cast<pid_t>(std::stoi(e->d_name)));
    if (policy == SCHED_FIFO) ++fifo;
    if (policy == SCHED_OTHER) ++normal;
  }
  closedir(dir);
  EXPECT_EQ(fifo, 1) << "threads at SCHED_FIFO";
  EXPECT_GE(normal, 2) << "at least the state thread and the DDS threads";
  vehicle->Signal(SIGTERM);
  const auto code = vehicle->Wait(10s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << vehicle->LogTail();
}

}  // namespace
}  // namespace rover::testing
