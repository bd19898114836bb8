#pragma once
// One teleop run over an emulated link, for the link tests and the link benchmark: two
// hosts (network namespaces), rover-link-emulator on each (docs/LINKS.md); the vehicle
// and a recorder on host 0, rover-operator driving a mission on host 1 over the
// decimated state stream; every process on UDP over its host's own interface without
// shared memory, so every byte between the hosts crosses the link. Scored from the
// recording (support/link_score.hpp) and the operator's log.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "emulated_link.hpp"
#include "link_score.hpp"
#include "netns.hpp"
#include "process.hpp"

namespace rover::testing {

struct TeleopRunOptions {
  std::string vehicle_bin;
  std::string operator_bin;
  std::string bridge_bin;
  int domain = 0;
  std::filesystem::path out_dir;           ///< the recording, the operator's output, the logs
  EmulatedLinkOptions link;                ///< profile and flags of both hosts' emulators
  std::string mission;                     ///< a mission file
  std::vector<std::string> vehicle_args;   ///< after the common ones (e.g. {"--course", "step40"})
  std::vector<std::string> operator_args;  ///< e.g. {"--publish-frames", "2", "--bulk-limit", "150"}
  double timeout_s = 90.0;                 ///< for the operator's mission
};

struct TeleopRunResult {
  std::string error;       ///< "" when the run happened (the hosts, links and processes started)
  int operator_exit = -1;  ///< -1: it did not finish in time (then killed)
  LinkRecording recording;
  std::vector<double> command_to_wheel_s;
  /// The operator's own figures at exit ("link to rover1 at exit: ..."), -1 when absent.
  double operator_one_way_s = -1.0;
  double operator_rtt_s = -1.0;
  double operator_state_loss = -1.0;
  std::vector<LinkCounts> link_counts;  ///< per host, at the emulators' stop
  std::string logs;                     ///< the tails of every process's log, for failures
};

/// `argv` on host k on UDP over its own interface without shared memory (namespaces
/// share /dev/shm, which would bypass the link); stdout+stderr to `log` ("" = default).
[[nodiscard]] std::unique_ptr<Process> StartOnLinkHost(const NetnsHosts& hosts, int k,
                                                       std::vector<std::string> argv,
                                                       const std::string& log = "");

/// The run; its processes and namespaces are gone when it returns.
[[nodiscard]] TeleopRunResult RunTeleopOverLink(const TeleopRunOptions& options);

/// The operator's "link to <id> at exit: ..." figures from its log: RTT, one-way
/// (median) and state loss; -1 each when the line is missing.
void ParseOperatorLinkSummary(const std::string& log, TeleopRunResult* out);

}  // namespace rover::testing
