// rover-vehicle as a real process with a separate command publisher: when the
// publisher dies (SIGKILL) or freezes (SIGSTOP), the vehicle's published state
// shows zero wheel rates within cmd_timeout + 2 loop periods, and it moves again
// only on fresh enabled commands.
#include <sched.h>
#include <signal.h>
#include <sys/types.h>

#include <dirent.h>

#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "stack_test.hpp"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;

class VehicleFailsafe : public StackTest {
 protected:
  void SetUp() override {
    StackTest::SetUp();
    if (HasFatalFailure()) return;
    vehicle_ = Process::Start(Vehicle({"--vehicle-id", "rover1", "--course", "flat"}));
    ASSERT_TRUE(vehicle_);
  }
  std::unique_ptr<Process> StartCommander() {
    return Process::Start({ROVER_TEST_COMMANDER_BIN, "--domain", std::to_string(domain_), "--vehicle-id",
                           "rover1", "--vx", "0.3"});
  }
  std::unique_ptr<Process> vehicle_;
};

TEST_F(VehicleFailsafe, CommanderKilledStopsWithinTimeoutAndOnlyFreshCommandsRestart) {
  auto commander = StartCommander();
  ASSERT_TRUE(commander);
  ASSERT_TRUE(WaitDriving(*monitor_, 20s)) << vehicle_->LogTail() << commander->LogTail();
  const std::size_t before = monitor_->Count();
  commander->Signal(SIGKILL);
  ExpectWatchdogStopInTime(*monitor_, before, "SIGKILL");
  // Stays stopped with nobody commanding: half a second of states, all at zero.
  const std::size_t stopped = monitor_->Count();
  ASSERT_TRUE(WaitForStates(*monitor_, stopped + static_cast<std::size_t>(kStateRateHz / 2), 10s));
  ExpectWheelsZeroSince(*monitor_, stopped, "no commander");
  // A restarted commander (fresh, enabled commands) drives it again.
  auto again = StartCommander();
  EXPECT_TRUE(WaitDriving(*monitor_, 20s)) << vehicle_->LogTail();
}

TEST_F(VehicleFailsafe, CommanderStoppedStopsAndResumesOnFreshCommands) {
  auto commander = StartCommander();
  ASSERT_TRUE(commander);
  ASSERT_TRUE(WaitDriving(*monitor_, 20s)) << vehicle_->LogTail() << commander->LogTail();
  const std::size_t before = monitor_->Count();
  commander->Signal(SIGSTOP);
  ExpectWatchdogStopInTime(*monitor_, before, "SIGSTOP");
  commander->Signal(SIGCONT);
  // Its next commands are stamped after the stop: they re-arm the vehicle.
  EXPECT_TRUE(WaitDriving(*monitor_, 10s)) << vehicle_->LogTail();
}

TEST_F(VehicleFailsafe, SigtermZeroesTheWheelsAndExitsCleanly) {
  auto commander = StartCommander();
  ASSERT_TRUE(WaitDriving(*monitor_, 20s)) << vehicle_->LogTail();
  vehicle_->Signal(SIGTERM);
  ExpectExit(*vehicle_, 0, 10s, "rover-vehicle after SIGTERM");
  ASSERT_TRUE(WaitUntil(
      [&] {
        msg::VehicleState s;
        return monitor_->HasLatest(&s) && s.mode_detail() == "vehicle shutting down";
      },
      2s));
  msg::VehicleState last;
  monitor_->HasLatest(&last);
  EXPECT_EQ(MaxAbsWheelCommand(last), 0.0);
}

// With --rt-priority only the loop thread runs at SCHED_FIFO: the DDS threads and the
// state thread (DDS writes, monitoring) keep normal scheduling. Threads inherit the
// policy of their creator, so each thread's policy is checked, not the process's.
class VehicleRealtime : public StackTest {};

TEST_F(VehicleRealtime, OnlyTheLoopThreadIsRealtime) {
  StateMonitor states(*participant_, "rover-rt");
  auto vehicle = Process::Start(
      Vehicle({"--vehicle-id", "rover-rt", "--course", "flat", "--rt-priority", "5", "--duration", "20"}));
  ASSERT_TRUE(vehicle);
  // Whether it got SCHED_FIFO is only in its log (it runs either way).
  auto log = [&] { return ReadFile(vehicle->log_path()); };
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
  // The state thread publishes: the loop runs and every thread exists.
  ASSERT_TRUE(WaitUntil([&] { return states.Count() > 0; }, 20s)) << vehicle->LogTail();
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
  ExpectExit(*vehicle, 0, 10s, "rover-vehicle after SIGTERM");
}

}  // namespace
}  // namespace rover::testing
