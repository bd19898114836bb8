#pragma once
// What the multi-process stack tests share: the vehicle's command line
// (vehicle_args.hpp), a fixture with a private domain, a scratch folder, a participant
// and a StateMonitor, the stop checks on the published state, and the independent Node
// readers of tests/interop/mcap_reader.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "process.hpp"
#include "rover/common/clock.hpp"
#include "rover/dds/endpoint.hpp"
#include "state_monitor.hpp"
#include "vehicle_args.hpp"

namespace rover::testing {

/// A private DDS domain (FreshDomainId), a scratch folder removed afterwards, a
/// participant on the domain named after the test suite, and a StateMonitor of rover1.
class StackTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string suite = ::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name();
    domain_ = FreshDomainId();
    out_ = std::filesystem::temp_directory_path() /
           ("roverlink_" + suite + "_" + std::to_string(::getpid()) + "_" + std::to_string(domain_));
    std::filesystem::remove_all(out_);
    std::filesystem::create_directories(out_);
    dds::ParticipantOptions options;
    options.domain_id = domain_;
    options.name = suite;
    auto participant = dds::Participant::Create(options);
    ASSERT_TRUE(participant.ok()) << participant.status().message();
    participant_ = std::move(participant).value();
    monitor_ = std::make_unique<StateMonitor>(*participant_, "rover1");
    ASSERT_TRUE(monitor_->ok());
  }
  void TearDown() override { std::filesystem::remove_all(out_); }

  std::string D() const { return std::to_string(domain_); }
#ifdef ROVER_VEHICLE_BIN
  std::vector<std::string> Vehicle(const std::vector<std::string>& extra = {}) const {
    return VehicleArgv(ROVER_VEHICLE_BIN, domain_, extra);
  }
#endif

  int domain_ = 0;
  std::filesystem::path out_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<StateMonitor> monitor_;
};

/// The latest published state is DRIVING with the wheels turning.
inline bool WaitDriving(const StateMonitor& monitor, std::chrono::milliseconds timeout) {
  return WaitUntil(
      [&] {
        msg::VehicleState s;
        return monitor.HasLatest(&s) && s.mode() == msg::MODE_DRIVING && MaxAbsWheelCommand(s) > 1.0;
      },
      timeout);
}

/// Waits until the monitor holds at least `count` states: an observation window
/// measured in the vehicle's state periods (kStateRateHz), not in the test's clock.
inline bool WaitForStates(const StateMonitor& monitor, std::size_t count, std::chrono::milliseconds timeout) {
  return WaitUntil([&] { return monitor.Count() >= count; }, timeout);
}

/// The latest published state has zero wheel commands and the rover at rest.
inline bool WaitAtRest(const StateMonitor& monitor, std::chrono::milliseconds timeout) {
  return WaitUntil(
      [&] {
        msg::VehicleState s;
        return monitor.HasLatest(&s) && MaxAbsWheelCommand(s) == 0.0 &&
               std::abs(s.measured_twist().linear_mps().x()) < 1e-3;
      },
      timeout);
}

/// After the command stream stopped (at state index `from_index`): the wheels turn
/// only on a fresh command and the first published state with zero wheel commands is
/// the watchdog's stop, not before the command timeout. Both are read from the
/// vehicle's own command age in each state, not from the test's clock, so a loaded
/// machine that holds the vehicle's loop back (no state for a while) changes nothing:
/// the first state after such a pause is already the stop. Where the states came at
/// their rate, the stop is also within two loop periods of the timeout.
inline void ExpectWatchdogStopInTime(const StateMonitor& monitor, std::size_t from_index,
                                     const std::string& what) {
  ASSERT_TRUE(WaitUntil(
      [&] {
        msg::VehicleState s;
        return monitor.HasLatest(&s) && MaxAbsWheelCommand(s) == 0.0;
      },
      std::chrono::seconds(5)))
      << what << ": the vehicle never stopped";
  const auto states = monitor.Snapshot();
  const msg::VehicleState* first_zero = nullptr;
  const msg::VehicleState* last_moving = nullptr;
  for (std::size_t i = from_index; i < states.size(); ++i) {
    if (MaxAbsWheelCommand(states[i]) > 0.0) {
      last_moving = &states[i];
      EXPECT_LE(states[i].command_age_s(), kCmdTimeoutS + kPeriodS)
          << what << ": wheels turning on a command " << states[i].command_age_s() << " s old, seq "
          << states[i].seq();
    } else {
      first_zero = &states[i];
      break;
    }
  }
  ASSERT_NE(first_zero, nullptr) << what << ": no zero-wheel state";
  EXPECT_EQ(first_zero->mode(), msg::MODE_STOPPED_NO_COMMAND) << what << ": " << first_zero->mode_detail();
  EXPECT_GT(first_zero->command_age_s(), kCmdTimeoutS - 0.03) << what << ": stopped before the timeout?";
  const bool states_at_their_rate =
      last_moving != nullptr && first_zero->seq() == last_moving->seq() + 1 &&
      NsToS(first_zero->stamp_ns() - last_moving->stamp_ns()) <= 1.5 / kStateRateHz;
  if (states_at_their_rate) {
    EXPECT_LE(first_zero->command_age_s(), kCmdTimeoutS + 2 * kPeriodS)
        << what << ": wheels reached zero " << first_zero->command_age_s() << " s after the last command";
  }
}

/// Every state published from `from_index` on has zero wheel commands.
inline void ExpectWheelsZeroSince(const StateMonitor& monitor, std::size_t from_index,
                                  const std::string& what) {
  const auto states = monitor.Snapshot();
  ASSERT_GT(states.size(), from_index) << what << ": no state published since";
  for (std::size_t i = from_index; i < states.size(); ++i) {
    ASSERT_EQ(MaxAbsWheelCommand(states[i]), 0.0)
        << what << ": moved, state " << i << " seq " << states[i].seq();
  }
}

/// The process exits within `timeout` with `code`.
inline void ExpectExit(Process& process, int code, std::chrono::milliseconds timeout,
                       const std::string& what) {
  const auto exit_code = process.Wait(timeout);
  ASSERT_TRUE(exit_code.has_value()) << what << " did not exit\n" << process.LogTail();
  EXPECT_EQ(*exit_code, code) << what << "\n" << process.LogTail();
}

/// For each VehicleState a Node reader decoded (`last_messages`: its topic's
/// "lastMessages") that the monitor received too (by seq: either reader may miss a
/// sample, best effort), calls `compare(decoded, published)`; returns how many.
template <class Compare>
int ForEachRecordedState(const nlohmann::json& last_messages, const StateMonitor& monitor, Compare compare) {
  std::map<std::uint64_t, msg::VehicleState> published;
  for (const auto& st : monitor.Snapshot()) published[st.seq()] = st;
  int compared = 0;
  for (const auto& m : last_messages) {
    const auto& v = m["message"];
    const auto it = published.find(std::stoull(v["seq"].get<std::string>()));
    if (it == published.end()) continue;
    ++compared;
    compare(v, it->second);
  }
  return compared;
}

/// The fields every recorded-state check compares: the decoded value is what the
/// vehicle published, to the bit.
inline void ExpectSameStateFields(const nlohmann::json& v, const msg::VehicleState& e) {
  EXPECT_EQ(v["vehicle_id"].get<std::string>(), e.vehicle_id());
  EXPECT_EQ(v["stamp_ns"].get<std::string>(), std::to_string(e.stamp_ns()));
  EXPECT_EQ(v["mode"].get<int>(), static_cast<int>(e.mode()));
  EXPECT_EQ(v["position_w_m"]["x"].get<double>(), e.position_w_m().x());
  EXPECT_EQ(v["sigma"].get<double>(), e.sigma());
  EXPECT_EQ(v["traction"]["sagittal_semi_axes_n"][0].get<double>(), e.traction().sagittal_semi_axes_n()[0]);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(v["wheel_rate_command_radps"][k].get<double>(), e.wheel_rate_command_radps()[k]);
  }
}

#ifdef ROVER_SOURCE_DIR
/// The package of the Node readers (read_mcap.mjs, read_ros2.mjs, read_ros2_std.mjs).
inline std::filesystem::path NodeReaderDir() {
  return std::filesystem::path(ROVER_SOURCE_DIR) / "tests/interop/mcap_reader";
}

/// Runs `node <script> <recording> <args>`; `*json` is its output parsed (discarded if
/// it is not JSON); returns the command's result for failure messages.
inline CommandResult RunNodeReader(const std::string& script, const std::string& recording,
                                   const std::string& args, nlohmann::json* json) {
  CommandResult r =
      RunCommand("node '" + (NodeReaderDir() / script).string() + "' '" + recording + "' " + args + " 2>&1");
  *json = nlohmann::json::parse(r.output, nullptr, false);
  return r;
}

}  // namespace rover::testing

/// Skips the test when the Node readers are not installed (fails in CI, where
/// scripts/setup-node.sh has run).
#define ROVER_REQUIRE_NODE_READERS()                                                             \
  do {                                                                                           \
    if (!std::filesystem::exists(::rover::testing::NodeReaderDir() / "node_modules")) {          \
      if (std::getenv("CI") != nullptr) FAIL() << "node_modules missing: scripts/setup-node.sh"; \
      GTEST_SKIP() << "node_modules missing (run scripts/setup-node.sh)";                        \
    }                                                                                            \
  } while (false)
#endif  // ROVER_SOURCE_DIR
