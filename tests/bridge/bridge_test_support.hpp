#pragma once
// Helpers shared by the bridge tests: run rover-bridge / the test publisher as child
// processes, make a recording of a publisher run, read it back with rover::mcap.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "process.hpp"
#include "rover_msgs.h"

namespace rover::bridge_test {

struct RunResult {
  std::optional<int> exit_code;  ///< nullopt = timed out (then killed)
  std::string log;               ///< stdout + stderr
};

/// Runs a command to completion (killing it after `timeout`).
RunResult RunCommand(const std::vector<std::string>& argv,
                     std::chrono::milliseconds timeout = std::chrono::seconds(60));

/// A fresh path under the test temp dir.
std::string TempPath(const std::string& name);

struct PublisherRun {
  int count = 100;
  double rate_hz = 50.0;
  bool reliable = true;
  bool keep_all = true;
  bool estop = false;                      ///< published before the recorder starts (late joiner)
  bool unknown = false;                    ///< a topic of a type the contract does not know
  std::vector<std::string> recorder_args;  ///< extra `record` arguments
};

struct RecordingResult {
  std::string path;
  std::string recorder_log;
  std::string publisher_log;
  int domain = 0;
};

/// Starts the recorder (and the publisher; with estop the publisher first), waits for
/// the publisher to finish, then stops the recorder with SIGINT. Fails the current
/// test (ADD_FAILURE) and returns false if any step fails.
bool RecordPublisherRun(const PublisherRun& run, RecordingResult* out);

struct StateMessage {
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  rover::msg::VehicleState state;
};

/// Every message of `topic` in a file, decoded as VehicleState (log_time order).
/// Empty with a failure on a read or decode error.
std::vector<StateMessage> ReadStates(const std::string& path, const std::string& topic = "rt/rover/state");

/// Whether the independent Node reader's packages are installed (tests/interop/mcap_reader).
bool HaveNodeReader();

/// What @mcap/core's indexed reader (tests/interop/mcap_reader/read_mcap.mjs) makes of a
/// file: its JSON, with the process's failure as a test failure (use in ASSERT_NO_FATAL_FAILURE).
void ReadWithNode(const std::string& path, int last, nlohmann::json* json);

/// Median of the differences of consecutive values [same unit].
double MedianSpacing(const std::vector<double>& times);

}  // namespace rover::bridge_test
